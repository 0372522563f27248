// `skillsynth ik`: inverse kinematics of a robot described in config/*.yaml.
//
//   skillsynth ik --robot config/ur5.yaml --target x,y,z[,rx,ry,rz] [--seed q...] [--json]
//   skillsynth ik --robot config/gifu_hand.yaml --finger index --target x,y,z [--json]
//   skillsynth ik --robot ROBOT.yaml [--finger F] --targets targets.csv -o joints.csv
//
// Targets in metres, orientations as rotation vectors (rad). A trajectory CSV
// has a column t (s) and x,y,z[,rx,ry,rz]; for a hand without --finger, one
// group <finger>_x,<finger>_y,<finger>_z per finger to solve. Each sample is
// warm-started from the previous solution; the output is a recording CSV
// (t + joint names with _rad; a finger's f_dist follows f_mid and is omitted).
// A sample whose solution jumps to another branch (a joint step above
// --max-joint-step) is followed back onto the previous branch where it can be
// (continuous_ik.hpp). Exit 1 when a target is unreachable or a jump remains
// (the trajectory is still written, with the closest reachable postures).

#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "skillsynth/host/calib/numeric_csv.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/kinematics/continuous_ik.hpp"
#include "skillsynth/host/kinematics/robot_ik.hpp"
#include "skillsynth/host/recording.hpp"

namespace skillsynth::cli {
namespace {

namespace kin = skillsynth::host::kinematics;
using skillsynth::host::InputError;
using skillsynth::host::locate;

struct IkOptions {
  std::string robot;
  std::string finger;
  std::string target;
  std::vector<double> seed;
  std::string targets;
  std::string output;
  double max_joint_step_rad = kin::ContinuityOptions{}.max_joint_step_rad;
  bool json = false;
};

std::vector<double> toStd(const Eigen::VectorXd& v) {
  return {v.data(), v.data() + v.size()};
}

int runSingle(const IkOptions& o, const kin::RobotKinematics& robot) {
  const kin::Target target = kin::parseTarget(o.target, "--target");
  const kin::RobotIk ik(robot, o.finger);
  Eigen::VectorXd seed;
  if (!o.seed.empty()) {
    seed =
        Eigen::Map<const Eigen::VectorXd>(o.seed.data(), static_cast<Eigen::Index>(o.seed.size()));
  }
  const auto start = std::chrono::steady_clock::now();
  const kin::IkAnswer answer = ik.solve(target, o.seed.empty() ? nullptr : &seed);
  const double time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (o.json) {
    nlohmann::json j;
    j["robot"] = robot.name;
    if (!o.finger.empty()) {
      j["finger"] = o.finger;
    }
    j["joints"] = ik.jointNames();
    j["q_rad"] = toStd(answer.q_rad);
    j["solutions_rad"] = nlohmann::json::array();
    for (const auto& q : answer.all_q_rad) {
      j["solutions_rad"].push_back(toStd(q));
    }
    j["reachable"] = answer.reachable;
    j["position_error_m"] = answer.position_error_m;
    j["orientation_error_rad"] = answer.orientation_error_rad;
    j["time_s"] = time_s;
    if (ik.tableBuildSeconds() > 0.0) {
      j["table_build_s"] = ik.tableBuildSeconds();
      j["table_memory_bytes"] = ik.tableMemoryBytes();
    }
    std::cout << j.dump() << "\n";
  } else {
    std::cout << robot.name << (o.finger.empty() ? "" : " " + o.finger) << ", target " << o.target
              << "\n";
    const auto print = [&](const Eigen::VectorXd& q) {
      for (int i = 0; i < ik.dof(); ++i) {
        std::cout << (i ? ", " : "") << ik.jointNames()[static_cast<std::size_t>(i)] << " " << q[i];
      }
    };
    for (std::size_t k = 0; k < answer.all_q_rad.size(); ++k) {
      std::cout << "solution " << k + 1 << ": ";
      print(answer.all_q_rad[k]);
      std::cout << (answer.all_q_rad[k] == answer.q_rad ? "   <- nearest to the seed" : "") << "\n";
    }
    std::cout << (answer.reachable ? "q (rad): " : "unreachable; closest q (rad): ");
    print(answer.q_rad);
    std::cout << "\nposition error " << answer.position_error_m * 1e3 << " mm";
    if (target.has_orientation) {
      std::cout << ", orientation error " << answer.orientation_error_rad << " rad";
    }
    std::cout << ", time " << time_s * 1e6 << " us";
    if (ik.tableBuildSeconds() > 0.0) {
      std::cout << " (table: " << static_cast<double>(ik.tableMemoryBytes()) / 1e6
                << " MB built in " << ik.tableBuildSeconds() * 1e3 << " ms)";
    }
    std::cout << "\n";
  }
  return answer.reachable ? kExitOk : kExitFailed;
}

/// One part to solve along the trajectory and where its columns are.
struct Track {
  std::string part;  // finger name or "" for an arm
  std::unique_ptr<kin::RobotIk> ik;
  std::unique_ptr<kin::ContinuousIk> follow;  // warm start from the last sample, one branch
  std::vector<int> columns;                   // x, y, z[, rx, ry, rz]
  double position_scale = 1.0;                // to metres: 1 for x / x_m, 1e-3 for x_mm
};

/// The parts the targets' columns name: every finger with <finger>_x... on
/// the Gifu hand (without --finger), else the arm or --finger from x, y, z.
std::vector<Track> planTracks(const IkOptions& o, const kin::RobotKinematics& robot,
                              const host::calib::NumericCsv& csv) {
  std::vector<Track> tracks;
  const auto add_track = [&](const std::string& part, const std::string& prefix) {
    Track track;
    track.part = part;
    // Positions in metres (`x`, `x_m`) or millimetres (`x_mm`, as a
    // calibration in mm would give them), the unit from the column name.
    const bool mm = csv.find(prefix + "x_mm") >= 0;
    const std::string suffix = mm ? "_mm" : csv.find(prefix + "x_m") >= 0 ? "_m" : "";
    track.position_scale = mm ? 1e-3 : 1.0;
    for (const char* axis : {"x", "y", "z"}) {
      track.columns.push_back(csv.require((prefix + axis).append(suffix)));
    }
    if (csv.find(prefix + "rx") >= 0) {
      for (const char* axis : {"rx", "ry", "rz"}) {
        track.columns.push_back(csv.require(prefix + axis));
      }
    }
    track.ik = std::make_unique<kin::RobotIk>(robot, part);
    track.follow = std::make_unique<kin::ContinuousIk>(
        *track.ik, kin::ContinuityOptions{.max_joint_step_rad = o.max_joint_step_rad});
    tracks.push_back(std::move(track));
  };
  if (robot.model != kin::KinematicsModel::kGifuHand || !o.finger.empty()) {
    add_track(o.finger, "");
    return tracks;
  }
  std::vector<std::string> parts{"thumb"};
  for (const auto& f : robot.hand.fingers) {
    parts.push_back(f.name);
  }
  for (const auto& part : parts) {
    if (csv.find(part + "_x") >= 0 || csv.find(part + "_x_m") >= 0 ||
        csv.find(part + "_x_mm") >= 0) {
      add_track(part, part + "_");
    }
  }
  if (tracks.empty()) {
    throw InputError(locate(o.targets, csv.header_line,
                            "no <finger>_x,<finger>_y,<finger>_z columns (thumb, index, ...)"));
  }
  return tracks;
}

/// The joints along the targets and what went wrong where (file lines).
struct TrajectorySolve {
  host::Recording rec;
  std::vector<std::size_t> unreachable_lines;
  std::vector<std::size_t> jump_lines;
  std::size_t continued = 0;
  double worst_m = 0.0;
  double worst_step_rad = 0.0;
  double time_s = 0.0;
};

TrajectorySolve solveAlong(const IkOptions& o, const host::calib::NumericCsv& csv, int t_col,
                           std::vector<Track>& tracks) {
  TrajectorySolve out;
  host::Recording& rec = out.rec;
  rec.comments.push_back("skillsynth ik --robot " + o.robot + " --targets " + o.targets);
  for (const Track& track : tracks) {
    for (const auto& name : track.ik->jointNames()) {
      rec.columns.push_back(host::columnName(name, host::AngleUnit::kRad));
    }
  }
  const Eigen::Index n = csv.values.rows();
  rec.values.resize(n, static_cast<Eigen::Index>(rec.columns.size()));
  const auto start = std::chrono::steady_clock::now();
  for (Eigen::Index row = 0; row < n; ++row) {
    const std::size_t line = csv.lines[static_cast<std::size_t>(row)];
    const double t = csv.values(row, t_col);
    if (!rec.t_s.empty() && !(t > rec.t_s.back())) {
      throw InputError(locate(o.targets, line, "t must increase from one sample to the next"));
    }
    rec.t_s.push_back(t);
    Eigen::Index col = 0;
    bool row_ok = true;
    for (Track& track : tracks) {
      kin::Target target;
      const auto value = [&](std::size_t k) { return csv.values(row, track.columns[k]); };
      target.has_orientation = track.columns.size() == 6;
      target.pose = kin::poseFromRotationVector(
          track.position_scale * Eigen::Vector3d(value(0), value(1), value(2)),
          target.has_orientation ? Eigen::Vector3d(value(3), value(4), value(5))
                                 : Eigen::Vector3d::Zero());
      const kin::ContinuousIkStep step = track.follow->next(target);
      const kin::IkAnswer& answer = step.answer;
      out.continued += step.continued ? 1 : 0;
      out.worst_step_rad = std::max(out.worst_step_rad, step.joint_step_rad);
      if (step.jump && (out.jump_lines.empty() || out.jump_lines.back() != line)) {
        out.jump_lines.push_back(line);
      }
      rec.values.row(row).segment(col, track.ik->dof()) = answer.q_rad.transpose();
      col += track.ik->dof();
      if (!answer.reachable) {
        row_ok = false;
        out.worst_m = std::max(out.worst_m, answer.position_error_m);
      }
    }
    if (!row_ok) {
      out.unreachable_lines.push_back(line);
    }
  }
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

/// The result (JSON or a line), the warnings, and the exit status: a jump or
/// an unreachable sample fails the run (the closest postures are written).
int reportTrajectory(const IkOptions& o, const kin::RobotKinematics& robot,
                     const TrajectorySolve& r) {
  const Eigen::Index n = r.rec.values.rows();
  if (o.json) {
    nlohmann::json j;
    j["robot"] = robot.name;
    j["samples"] = n;
    j["columns"] = r.rec.columns;
    j["unreachable_samples"] = r.unreachable_lines.size();
    j["unreachable_lines"] = r.unreachable_lines;
    j["max_unreachable_error_m"] = r.worst_m;
    j["max_joint_step_rad"] = r.worst_step_rad;
    j["branch_jumps"] = r.jump_lines.size();
    j["jump_lines"] = r.jump_lines;
    j["continued_samples"] = r.continued;
    j["time_s"] = r.time_s;
    j["output"] = o.output;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "solved " << n << " samples in " << r.time_s * 1e3 << " ms ("
              << (n > 0 ? r.time_s / static_cast<double>(n) * 1e6 : 0.0)
              << " us per sample), wrote " << o.output << "\n";
  }
  if (r.continued > 0) {
    std::cerr << "skillsynth ik: " << r.continued
              << " samples kept on the previous branch by continuation (the warm-started "
                 "solve had jumped)\n";
  }
  if (!r.jump_lines.empty()) {
    std::cerr << "skillsynth ik: " << r.jump_lines.size()
              << " samples jump to another IK branch (a joint moves more than "
              << o.max_joint_step_rad << " rad in one sample, worst " << r.worst_step_rad
              << " rad), first at " << o.targets << ":" << r.jump_lines.front()
              << "; no continuous branch reaches them\n";
  }
  if (!r.unreachable_lines.empty()) {
    std::cerr << "skillsynth ik: " << r.unreachable_lines.size()
              << " samples unreachable (closest postures written, worst " << r.worst_m * 1e3
              << " mm), first at " << o.targets << ":" << r.unreachable_lines.front() << "\n";
  }
  return r.jump_lines.empty() && r.unreachable_lines.empty() ? kExitOk : kExitFailed;
}

int runTrajectory(const IkOptions& o, const kin::RobotKinematics& robot) {
  if (o.output.empty()) {
    throw InputError("ik: --targets needs -o joints.csv");
  }
  const host::calib::NumericCsv csv = host::calib::readNumericCsv(o.targets);
  const int t_col = csv.require("t");  // before the parts: a file without t is said so first
  std::vector<Track> tracks = planTracks(o, robot, csv);
  const TrajectorySolve solved = solveAlong(o, csv, t_col, tracks);
  host::writeRecording(o.output, solved.rec);
  return reportTrajectory(o, robot, solved);
}

const CommandRegistration kRegistration{
    "ik", "inverse kinematics: one target or a whole trajectory (UR, iiwa/any chain, Gifu fingers)",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<IkOptions>();
      sub.add_option("--robot", o->robot, "robot description, e.g. config/ur5.yaml")->required();
      sub.add_option("--finger", o->finger, "Gifu hand: thumb, index, middle, ring or little");
      sub.add_option("--target", o->target, "x,y,z[,rx,ry,rz] (m, rotation vector rad)");
      sub.add_option("--seed", o->seed, "seed joint angles (rad), space or comma separated")
          ->delimiter(',')
          ->expected(1, -1);
      sub.add_option("--targets", o->targets,
                     "trajectory CSV: t,x,y,z[,rx,ry,rz]; x,y,z in metres, or x_m.. / x_mm.. "
                     "(calibrate --apply writes x_m,y_m,z_m)");
      sub.add_option("-o,--output", o->output, "recording CSV of the joint trajectory");
      sub.add_option("--max-joint-step", o->max_joint_step_rad,
                     "--targets: a joint change above this from one sample to the next (rad) "
                     "is a branch jump: followed back onto the previous branch, else exit 1")
          ->capture_default_str()
          ->check(CLI::PositiveNumber);
      sub.add_flag("--json", o->json, "print one JSON object on standard output");
      return [o]() -> int {
        if (o->target.empty() == o->targets.empty()) {
          throw InputError("ik: give either --target x,y,z[,rx,ry,rz] or --targets FILE.csv");
        }
        const kin::RobotKinematics robot = kin::loadRobotKinematics(o->robot);
        return o->target.empty() ? runTrajectory(*o, robot) : runSingle(*o, robot);
      };
    }};

}  // namespace
}  // namespace skillsynth::cli
