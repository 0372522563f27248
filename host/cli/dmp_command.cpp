// `skillsynth dmp fit DEMO.csv -o dmp.json` imitates a demonstration with a
// DMP; `skillsynth dmp rollout dmp.json -o out.csv` runs it, optionally with
// a new start, goal and duration (issue 15; host/learn/dmp.hpp). The CSV has a
// header `t,<dimensions...>`: joint angles (a recording) or Cartesian
// coordinates alike; every column after `t` is one DMP dimension.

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
      throw InputError(option + ": '" + item + "' is not a number");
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
      fit->add_option("DEMO", o->input, "demonstration CSV: header t,<dimensions...>")->required();
      fit->add_option("-o,--output", o->output, "DMP JSON file")->required();
      fit->add_option("--weights", o->weights, "Gaussians per dimension (default 10)")
          ->check(CLI::Range(2, 1000));
      fit->add_option("--regularization", o->regularization, "ridge coefficient (default 0)")
          ->check(CLI::NonNegativeNumber);
      fit->add_flag("--json", o->json, "print one JSON object on standard output");
      CLI::App* roll = sub.add_subcommand("rollout", "run dmp.json -> CSV (t,<dimensions...>)");
      roll->add_option("DMP", o->input, "DMP JSON file from dmp fit")->required();
      roll->add_option("-o,--output", o->output, "rollout CSV")->required();
      roll->add_option("--start", o->start, "new start, comma-separated, one per dimension");
      roll->add_option("--goal", o->goal, "new goal, comma-separated, one per dimension");
      roll->add_option("--duration", o->duration_s, "new execution time (s)")
          ->check(CLI::PositiveNumber);
      roll->add_option("--dt", o->dt_s, "output step (s, default 0.01)")
          ->check(CLI::PositiveNumber);
      roll->add_flag("--json", o->json, "print one JSON object on standard output");
      return [o, fit]() -> int { return fit->parsed() ? runFit(*o) : runRollout(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
