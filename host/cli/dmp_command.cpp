// `skillsynth dmp fit DEMO.csv -o dmp.json` imitates a demonstration with a
// DMP; `skillsynth dmp rollout dmp.json -o out.csv` runs it, optionally with
// a new start, goal and duration (issue 15; host/learn/dmp.hpp). The CSV has a
// header `t,<dimensions...>`: joint angles (a recording) or Cartesian
// coordinates alike; every column after `t` is one DMP dimension. A CSV whose
// columns are exactly t,x,y,z,qw,qx,qy,qz is a pose trajectory and gets a
// Cartesian DMP (position + quaternion orientation, cartesian_dmp.hpp).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/host/calib/numeric_csv.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/learn/cartesian_dmp.hpp"
#include "skillsynth/host/learn/dmp.hpp"

namespace skillsynth::cli {
namespace {

using skillsynth::host::InputError;
namespace learn = skillsynth::host::learn;

struct DmpCliOptions {
  std::string input;
  std::string output;
  int weights = 10;
  double regularization = 0.0;
  std::string start;
  std::string goal;
  double duration_s = 0.0;
  double dt_s = 0.01;
  bool json = false;
};

Eigen::VectorXd parseVector(const std::string& text, const std::string& option, int size) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) {
        throw std::invalid_argument(item);
      }
    } catch (const std::exception&) {
      throw InputError((option + ": '").append(item).append("' is not a number"));
    }
  }
  if (static_cast<int>(v.size()) != size) {
    throw InputError(option + ": expected " + std::to_string(size) +
                     " comma-separated values, got " + std::to_string(v.size()));
  }
  return Eigen::Map<Eigen::VectorXd>(v.data(), size);
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

const std::vector<std::string> kPoseColumns = {"t", "x", "y", "z", "qw", "qx", "qy", "qz"};

std::string poseCsv(const std::string& source, const learn::CartesianDmpRollout& r) {
  std::string out = "# Cartesian DMP rollout of " + source + "\nt,x,y,z,qw,qx,qy,qz\n";
  for (std::size_t k = 0; k < r.t_s.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    const Eigen::Quaterniond& q = r.orientations[k];
    out += fmt(r.t_s[k]) + "," + fmt(r.positions(i, 0)) + "," + fmt(r.positions(i, 1)) + "," +
           fmt(r.positions(i, 2)) + "," + fmt(q.w()) + "," + fmt(q.x()) + "," + fmt(q.y()) + "," +
           fmt(q.z()) + "\n";
  }
  return out;
}

int runFitCartesian(const DmpCliOptions& o, const host::calib::NumericCsv& csv,
                    const std::vector<double>& t, const learn::DmpParameters& p) {
  const Eigen::MatrixXd positions = csv.values.middleCols(1, 3);
  std::vector<Eigen::Quaterniond> q;
  for (Eigen::Index i = 0; i < csv.values.rows(); ++i) {
    const Eigen::Quaterniond qi(csv.values(i, 4), csv.values(i, 5), csv.values(i, 6),
                                csv.values(i, 7));
    if (std::abs(qi.norm() - 1.0) > 1e-6) {
      throw InputError(
          host::locate(o.input, csv.lines[static_cast<std::size_t>(i)],
                       "qw,qx,qy,qz: not a unit quaternion (norm " + fmt(qi.norm()) + ")"));
    }
    q.push_back(qi);
  }
  const learn::CartesianDmp dmp = learn::imitateCartesianDmp(t, positions, q, p);
  base::writeFileAtomically(o.output, learn::cartesianDmpToJson(dmp));
  learn::CartesianDmpRolloutOptions ro;
  ro.dt_s = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  const auto r = learn::rolloutCartesianDmp(dmp, ro);
  const std::size_t n = std::min(r.t_s.size(), t.size());
  double max_p = 0.0;
  double max_angle = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    max_p = std::max(max_p, (r.positions.row(k) - positions.row(k)).norm());
    max_angle = std::max(max_angle, learn::quaternionDifference(r.orientations[i], q[i]).norm());
  }
  if (o.json) {
    nlohmann::json j = nlohmann::json::parse(learn::cartesianDmpToJson(dmp));
    j["input"] = o.input;
    j["output"] = o.output;
    j["samples"] = t.size();
    j["reproduction_max_position_error"] = max_p;
    j["reproduction_max_angle_error_rad"] = max_angle;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "dmp fit: " << o.input << " (" << t.size() << " poses, "
              << fmt(dmp.execution_time_s) << " s) -> " << o.output
              << " (Cartesian DMP: position + quaternion)\n  reproduction: largest position error "
              << max_p << " (column units), largest angle error " << max_angle << " rad\n";
  }
  return kExitOk;
}

int runRolloutCartesian(const DmpCliOptions& o, const std::string& text) {
  const learn::CartesianDmp dmp = learn::cartesianDmpFromJson(text, o.input);
  learn::CartesianDmpRolloutOptions ro;
  const auto pose = [](const Eigen::VectorXd& v, const std::string& option) {
    Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);  // not const: returned by move
    if (std::abs(q.norm() - 1.0) > 1e-6) {
      throw InputError(option + ": qw,qx,qy,qz must be a unit quaternion");
    }
    return q;
  };
  if (!o.start.empty()) {
    const Eigen::VectorXd v = parseVector(o.start, "--start", 7);
    ro.start_position = v.head<3>();
    ro.start_orientation = pose(v, "--start");
    ro.start_orientation_given = true;
  }
  if (!o.goal.empty()) {
    const Eigen::VectorXd v = parseVector(o.goal, "--goal", 7);
    ro.goal_position = v.head<3>();
    ro.goal_orientation = pose(v, "--goal");
    ro.goal_orientation_given = true;
  }
  ro.execution_time_s = o.duration_s;
  ro.dt_s = o.dt_s;
  const auto r = learn::rolloutCartesianDmp(dmp, ro);
  base::writeFileAtomically(o.output, poseCsv(o.input, r));
  const Eigen::Vector3d goal_p = ro.goal_position.size() > 0 ? Eigen::Vector3d(ro.goal_position)
                                                             : Eigen::Vector3d(dmp.position.goal);
  const Eigen::Quaterniond goal_q =
      ro.goal_orientation_given ? ro.goal_orientation : dmp.goal_orientation;
  const double dp = (r.positions.bottomRows(1).transpose() - goal_p).norm();
  const double da = learn::quaternionDifference(r.orientations.back(), goal_q).norm();
  if (o.json) {
    nlohmann::json j;
    j["input"] = o.input;
    j["output"] = o.output;
    j["samples"] = r.t_s.size();
    j["duration_s"] = r.t_s.back();
    j["final_position_error"] = dp;
    j["final_angle_error_rad"] = da;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "dmp rollout: " << o.input << " -> " << o.output << ", " << r.t_s.size()
              << " poses over " << fmt(r.t_s.back()) << " s; final distance to the goal " << dp
              << ", angle " << da << " rad\n";
  }
  return kExitOk;
}

int runFit(const DmpCliOptions& o) {
  const auto csv = host::calib::readNumericCsv(o.input);
  if (csv.columns.empty() || csv.columns.front() != "t" || csv.columns.size() < 2) {
    throw InputError(host::locate(o.input, csv.header_line, "header must be t,<dimensions...>"));
  }
  if (csv.values.rows() < 3) {
    throw InputError(host::locate(o.input, 0, "need at least 3 samples"));
  }
  std::vector<double> t(static_cast<std::size_t>(csv.values.rows()));
  for (Eigen::Index i = 0; i < csv.values.rows(); ++i) {
    t[static_cast<std::size_t>(i)] = csv.values(i, 0);
    if (i > 0 && !(t[static_cast<std::size_t>(i)] > t[static_cast<std::size_t>(i - 1)])) {
      throw InputError(host::locate(o.input, csv.lines[static_cast<std::size_t>(i)],
                                    "t must increase strictly"));
    }
  }
  learn::DmpParameters p;
  p.weights_per_dimension = o.weights;
  p.regularization = o.regularization;
  if (csv.columns == kPoseColumns) {
    return runFitCartesian(o, csv, t, p);
  }
  const learn::Dmp dmp =
      learn::imitateDmp(t, csv.values.rightCols(csv.values.cols() - 1), p,
                        std::vector<std::string>(csv.columns.begin() + 1, csv.columns.end()));
  base::writeFileAtomically(o.output, learn::dmpToJson(dmp));
  // How well the DMP reproduces its own demonstration (same start, goal, duration, dt).
  learn::DmpRolloutOptions ro;
  ro.dt_s = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  const auto r = learn::rolloutDmp(dmp, ro);
  const Eigen::Index n = std::min<Eigen::Index>(r.y.rows(), csv.values.rows());
  const double max_err = (r.y.topRows(n) - csv.values.rightCols(csv.values.cols() - 1).topRows(n))
                             .cwiseAbs()
                             .maxCoeff();
  if (o.json) {
    nlohmann::json j = nlohmann::json::parse(learn::dmpToJson(dmp));
    j["input"] = o.input;
    j["output"] = o.output;
    j["samples"] = t.size();
    j["reproduction_max_error"] = max_err;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "dmp fit: " << o.input << " (" << t.size() << " samples, " << dmp.dimensions()
              << " dimensions, " << fmt(dmp.execution_time_s) << " s) -> " << o.output << "\n  "
              << o.weights << " weights per dimension, alpha_y " << p.alpha_y << ", beta_y "
              << p.beta_y << "\n  reproduction: largest error " << max_err
              << " (column units) at the demonstration's rate\n";
  }
  return kExitOk;
}

int runRollout(const DmpCliOptions& o) {
  std::ifstream in(o.input);
  if (!in) {
    throw InputError(host::locate(o.input, 0, "cannot open"));
  }
  std::stringstream text;
  text << in.rdbuf();
  if (text.str().find("\"skillsynth-cartesian-dmp-1\"") != std::string::npos) {
    return runRolloutCartesian(o, text.str());
  }
  const learn::Dmp dmp = learn::dmpFromJson(text.str(), o.input);
  learn::DmpRolloutOptions ro;
  if (!o.start.empty()) {
    ro.start = parseVector(o.start, "--start", dmp.dimensions());
  }
  if (!o.goal.empty()) {
    ro.goal = parseVector(o.goal, "--goal", dmp.dimensions());
  }
  ro.execution_time_s = o.duration_s;
  ro.dt_s = o.dt_s;
  const auto r = learn::rolloutDmp(dmp, ro);
  std::string out = "# DMP rollout of " + o.input + "\nt";
  for (int d = 0; d < dmp.dimensions(); ++d) {
    out += "," +
           (dmp.names.empty() ? "y" + std::to_string(d) : dmp.names[static_cast<std::size_t>(d)]);
  }
  out += "\n";
  for (std::size_t k = 0; k < r.t_s.size(); ++k) {
    out += fmt(r.t_s[k]);
    for (int d = 0; d < dmp.dimensions(); ++d) {
      out += "," + fmt(r.y(static_cast<Eigen::Index>(k), d));
    }
    out += "\n";
  }
  base::writeFileAtomically(o.output, out);
  const Eigen::VectorXd last = r.y.row(r.y.rows() - 1).transpose();
  const Eigen::VectorXd goal = ro.goal.size() > 0 ? ro.goal : dmp.goal;
  if (o.json) {
    nlohmann::json j;
    j["input"] = o.input;
    j["output"] = o.output;
    j["samples"] = r.t_s.size();
    j["duration_s"] = r.t_s.back();
    j["final"] = std::vector<double>(last.data(), last.data() + last.size());
    j["goal"] = std::vector<double>(goal.data(), goal.data() + goal.size());
    j["final_goal_error"] = (last - goal).norm();
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "dmp rollout: " << o.input << " -> " << o.output << ", " << r.t_s.size()
              << " samples over " << fmt(r.t_s.back()) << " s; final distance to the goal "
              << (last - goal).norm() << "\n";
  }
  return kExitOk;
}

const CommandRegistration kRegistration{
    "dmp", "imitate a demonstration with a DMP (fit) or run a DMP (rollout)",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<DmpCliOptions>();
      sub.require_subcommand(1);
      CLI::App* fit = sub.add_subcommand("fit", "imitate DEMO.csv (t,<dimensions...>) -> dmp.json");
      fit->add_option("DEMO", o->input,
                      "demonstration CSV: header t,<dimensions...>; t,x,y,z,qw,qx,qy,qz gives a "
                      "Cartesian DMP (quaternion orientation)")
          ->required();
      fit->add_option("-o,--output", o->output, "DMP JSON file")->required();
      fit->add_option("--weights", o->weights, "Gaussians per dimension (default 10)")
          ->check(CLI::Range(2, 1000));
      fit->add_option("--regularization", o->regularization, "ridge coefficient (default 0)")
          ->check(CLI::NonNegativeNumber);
      fit->add_flag("--json", o->json, "print one JSON object on standard output");
      CLI::App* roll = sub.add_subcommand("rollout", "run dmp.json -> CSV (t,<dimensions...>)");
      roll->add_option("DMP", o->input, "DMP JSON file from dmp fit")->required();
      roll->add_option("-o,--output", o->output, "rollout CSV")->required();
      roll->add_option(
          "--start", o->start,
          "new start, comma-separated, one per dimension (Cartesian: x,y,z,qw,qx,qy,qz)");
      roll->add_option(
          "--goal", o->goal,
          "new goal, comma-separated, one per dimension (Cartesian: x,y,z,qw,qx,qy,qz)");
      roll->add_option("--duration", o->duration_s, "new execution time (s)")
          ->check(CLI::PositiveNumber);
      roll->add_option("--dt", o->dt_s, "output step (s, default 0.01)")
          ->check(CLI::PositiveNumber);
      roll->add_flag("--json", o->json, "print one JSON object on standard output");
      return [o, fit]() -> int { return fit->parsed() ? runFit(*o) : runRollout(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
