// `skillsynth embody SEGMENT --robot config/ur5.yaml -o joints.csv`: maps a
// demonstrated hand trajectory into a robot's workspace with the BesMan
// embodiment mapping (issue 15; host/learn/embodiment.hpp) and writes the
// joint trajectory as a recording CSV. SEGMENT is a CSV `t,x,y,z[,rx,ry,rz]`
// (m, rotation vector) or a motion-capture TSV with --frames FIRST:LAST.

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "command_registry.hpp"
#include "embody_options.hpp"
#include "embody_report.hpp"
#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/host/calib/numeric_csv.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/learn/embodiment.hpp"
#include "skillsynth/host/learn/embodiment_plot.hpp"
#include "skillsynth/host/learn/hand_pose_trajectory.hpp"
#include "skillsynth/host/recording.hpp"

namespace skillsynth::cli {
namespace {

using skillsynth::host::InputError;
namespace learn = skillsynth::host::learn;
namespace kin = skillsynth::host::kinematics;

/// A mocap TSV's hand poses over --frames FIRST:LAST (default: every frame).
learn::PoseTrajectory readTsvSegment(const EmbodyCliOptions& o) {
  const auto rec = host::readMocapTsv(o.segment);
  int first = rec.frames.front();
  int last = rec.frames.back();
  if (!o.frames.empty()) {
    const auto colon = o.frames.find(':');
    try {
      if (colon == std::string::npos) {
        throw std::invalid_argument(o.frames);
      }
      first = std::stoi(o.frames.substr(0, colon));
      last = std::stoi(o.frames.substr(colon + 1));
    } catch (const std::exception&) {
      throw InputError("--frames: expected FIRST:LAST frame numbers, got '" + o.frames + "'");
    }
  }
  return learn::handPoseTrajectory(rec, first, last);
}

/// A CSV `t,x,y,z[,rx,ry,rz]` (m, rotation vector); `has_orientation` says
/// whether it gave rx, ry, rz.
learn::PoseTrajectory readCsvSegment(const EmbodyCliOptions& o, bool& has_orientation) {
  const auto csv = host::calib::readNumericCsv(o.segment);
  const int t = csv.require("t");
  const int x = csv.require("x");
  const int y = csv.require("y");
  const int z = csv.require("z");
  const int rx = csv.find("rx");
  has_orientation = rx >= 0;
  const int ry = has_orientation ? csv.require("ry") : -1;
  const int rz = has_orientation ? csv.require("rz") : -1;
  learn::PoseTrajectory tr;
  for (Eigen::Index i = 0; i < csv.values.rows(); ++i) {
    const Eigen::Vector3d p(csv.values(i, x), csv.values(i, y), csv.values(i, z));
    const Eigen::Vector3d r =
        has_orientation ? Eigen::Vector3d(csv.values(i, rx), csv.values(i, ry), csv.values(i, rz))
                        : Eigen::Vector3d::Zero();
    const double ti = csv.values(i, t);
    if (!tr.t_s.empty() && !(ti > tr.t_s.back())) {
      throw InputError(host::locate(o.segment, csv.lines[static_cast<std::size_t>(i)],
                                    "t must increase strictly"));
    }
    tr.t_s.push_back(ti);
    tr.poses.push_back(kin::poseFromRotationVector(p, r));
  }
  if (tr.size() < 4) {
    throw InputError(host::locate(o.segment, 0, "need at least 4 samples"));
  }
  return tr;
}

/// The segment as a pose trajectory (m), from a CSV or a mocap TSV.
learn::PoseTrajectory readSegment(const EmbodyCliOptions& o, bool& has_orientation) {
  const bool tsv = o.segment.size() > 4 && o.segment.substr(o.segment.size() - 4) == ".tsv";
  if (tsv) {
    has_orientation = true;
    return readTsvSegment(o);
  }
  if (!o.frames.empty()) {
    throw InputError("--frames applies to a motion-capture .tsv segment");
  }
  return readCsvSegment(o, has_orientation);
}

/// --plot, drawn for a failed mapping too: the figure shows where it goes wrong.
void plotMapping(const EmbodyCliOptions& o, const learn::EmbodimentTarget& target,
                 const learn::EmbodimentResult& r) {
  try {
    learn::plotEmbodiment(r, target,
                          "skillsynth embody " + o.segment + " on " + target.name() +
                              (r.ok() ? ": all checks passed" : ": FAILED " + r.failures.front()),
                          o.plot);
  } catch (const std::runtime_error& e) {
    throw InputError(std::string("--plot: ") + e.what());
  }
}

int run(const EmbodyCliOptions& o) {
  const learn::EmbodimentTarget target = learn::loadEmbodimentTarget(o.robot);
  bool has_orientation = false;
  learn::PoseTrajectory demo = readSegment(o, has_orientation);
  if (o.orientation == "fixed" || !has_orientation) {
    const Eigen::Matrix3d tool = fixedToolRotation(o, target);
    for (auto& p : demo.poses) {
      p.linear() = tool;
    }
  }
  const learn::EmbodimentResult r = learn::embodyTrajectory(demo, target, embodimentOptions(o));
  const bool write = r.ok() || o.write_failed;
  if (write) {
    host::writeRecording(o.output, embodiedRecording(o, target, r));
  }
  if (!o.plot.empty()) {
    plotMapping(o, target, r);
  }
  if (o.json) {
    std::cout << embodyReportJson(o, target.name(), r, write).dump() << "\n";
  } else {
    printEmbodyReport(std::cout, o, target.name(), r, write);
  }
  return r.ok() ? kExitOk : kExitFailed;
}

const CommandRegistration kRegistration{
    "embody",
    "map a demonstrated hand trajectory into a robot's workspace (CMA-ES, IK, "
    "checks)",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<EmbodyCliOptions>();
      sub.add_option("SEGMENT", o->segment,
                     "CSV t,x,y,z[,rx,ry,rz] (m, rotation vector) or mocap .tsv")
          ->required();
      sub.add_option("--robot", o->robot, "robot description YAML (kinematics: ur or chain)")
          ->required();
      sub.add_option("-o,--output", o->output, "joint trajectory (recording CSV, rad)")->required();
      sub.add_option("--frames", o->frames, "mocap .tsv: FIRST:LAST frame numbers");
      sub.add_option("--orientation", o->orientation,
                     "fixed (the tool keeps --tool-rotvec) or demo (the "
                     "segment's orientation)")
          ->check(CLI::IsMember({"fixed", "demo"}));
      sub.add_option("--tool-rotvec", o->tool_rotvec,
                     "fixed tool orientation rx,ry,rz (rad; default: the description's "
                     "kinematics.embodiment.tool_rotvec_rad, else 3.14159,0,0: pointing down)");
      sub.add_option("--free", o->free,
                     "free map parameters: offset, rotation, scale, "
                     "comma-separated (default offset)");
      sub.add_option("--window", o->window, "mean filter window in samples (odd, 1 = off)")
          ->check(CLI::Range(1, 101));
      sub.add_option("--max-evaluations", o->max_evaluations, "CMA-ES budget (0: 100 (k + 1))");
      sub.add_option("--seed", o->seed, "CMA-ES seed");
      sub.add_option("--plot", o->plot,
                     "PNG: the paths and the arm in the robot's workspace, and the joints "
                     "(gnuplot; drawn for a failed mapping too)");
      sub.add_flag("--write-failed", o->write_failed,
                   "write the joint trajectory even when a check fails (it "
                   "says so in a comment)");
      sub.add_flag("--json", o->json, "print one JSON object on standard output");
      return [o]() -> int {
        if (o->window % 2 == 0) {
          throw InputError("--window: must be odd");
        }
        return run(*o);
      };
    }};

}  // namespace
}  // namespace skillsynth::cli
