#include "learn_transfer.hpp"

#include <time.h>

#include <Eigen/Core>
#include <algorithm>
#include <filesystem>
#include <utility>

#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/host/learn/dmp.hpp"
#include "skillsynth/host/learn/dtw.hpp"
#include "skillsynth/host/recording.hpp"

namespace skillsynth::cli {
namespace {

namespace fs = std::filesystem;
namespace learn = host::learn;

/// CPU time of this thread (s): on a machine shared with builds the wall
/// time of a mapping says more about the load than about the mapping.
double threadCpuSeconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// How much slower the DMP would have to run to stay within the velocity
/// limits (velocity scales with 1 / time): reported, not applied.
double timeScaleNeeded(const learn::EmbodimentResult& res, const learn::EmbodimentTarget& target) {
  double scale = 1.0;
  for (int j = 0; j < target.dof(); ++j) {
    scale = std::max(scale, res.max_velocity_rad_s[j] / target.velocity_max_rad_s[j]);
  }
  return scale;
}

/// The DMP of the mapped joint trajectory, rolled out at the demonstration's
/// rate; its tool path and the mapping's against the demonstration as the map
/// places it in the robot's frame (before smoothing): what the robot would
/// execute (the DMP) and what the mapping gave (the smoothed joint
/// trajectory's tool). Writes the joints and the DMP.
void imitateAndCompare(const LearnSegment& seg, const learn::PoseTrajectory& demo,
                       const learn::EmbodimentTarget& target, const learn::EmbodimentResult& res,
                       const std::string& output, TransferOutcome& out) {
  const learn::Dmp dmp = learn::imitateDmp(res.mapped.t_s, res.q_rad, {}, target.joint_names);
  learn::DmpRolloutOptions ro;
  ro.dt_s = (res.mapped.t_s.back() - res.mapped.t_s.front()) /
            static_cast<double>(res.mapped.t_s.size() - 1);
  const auto roll = learn::rolloutDmp(dmp, ro);
  Eigen::MatrixXd tool(roll.y.rows(), 3);
  for (Eigen::Index i = 0; i < roll.y.rows(); ++i) {
    const host::kinematics::JointVector q = roll.y.row(i).transpose();
    tool.row(i) = target.kinematics.chain.forward(q).translation().transpose();
  }
  const Eigen::MatrixXd placed = learn::positions(learn::applyEmbodimentMap(demo, res.parameters));
  out.average_dtw_m = learn::dynamicTimeWarping(tool, placed).average_distance;
  out.average_dtw_mapping_m = learn::dynamicTimeWarping(res.achieved_m, placed).average_distance;
  const std::string base = seg.run + "_" + std::to_string(seg.index) + "_" + target.name();
  host::Recording rec;
  rec.comments.push_back("skillsynth learn: " + seg.run + " segment " + std::to_string(seg.index) +
                         " (" + seg.label + ") on " + target.name());
  for (const auto& n : target.joint_names) {
    rec.columns.push_back(host::columnName(n, host::AngleUnit::kRad));
  }
  rec.t_s = res.mapped.t_s;
  rec.values = res.q_rad;
  host::writeRecording((fs::path(output) / (base + "_joints.csv")).string(), rec);
  base::writeFileAtomically((fs::path(output) / (base + "_dmp.json")).string(),
                            learn::dmpToJson(dmp));
}

}  // namespace

TransferSettings transferSettings(const LearnCliOptions& o, const FreeMapParameters& free) {
  TransferSettings s;
  s.embodiment.cma.seed = o.seed;
  s.embodiment.free_offset = free.offset;
  s.embodiment.free_rotation = free.rotation;
  s.embodiment.free_scale = free.scale;
  s.plot = o.plot;
  s.output = o.output;
  return s;
}

void holdToolOrientation(learn::PoseTrajectory& demo, const learn::EmbodimentTarget& target) {
  const Eigen::Matrix3d tool_rotation =
      host::kinematics::rotationFromVector(target.tool_rotvec_rad);
  for (auto& p : demo.poses) {
    p.linear() = tool_rotation;
  }
}

TransferOutcome transferSegment(const LearnSegment& segment, const learn::PoseTrajectory& demo,
                                const learn::EmbodimentTarget& target,
                                const TransferSettings& settings) {
  TransferOutcome out;
  if (demo.size() < 4) {
    out.failures = {"too short: fewer than 4 samples"};
    out.failure_kinds.insert("too short");
    return out;
  }
  out.embodied = true;
  const double cpu0 = threadCpuSeconds();
  const auto res = learn::embodyTrajectory(demo, target, settings.embodiment);
  out.mapping_cpu_ms = 1000.0 * (threadCpuSeconds() - cpu0);
  out.mapping_s = res.total_s;
  out.transferred = res.ok();
  out.failures = res.failures;
  out.offset_m = res.parameters.offset_m;
  if (settings.plot) {
    learn::WorkspacePath wp;
    wp.transferred = res.ok();
    wp.path_m = res.ok() ? res.achieved_m : learn::positions(res.mapped);
    out.path = std::move(wp);
  }
  if (res.ok()) {
    imitateAndCompare(segment, demo, target, res, settings.output, out);
    return out;
  }
  for (const auto& f : res.failures) {
    out.failure_kinds.insert(f.substr(0, f.find(':')));
  }
  if (out.failure_kinds == std::set<std::string>{"velocity"}) {
    out.time_scale_needed = timeScaleNeeded(res, target);
  }
  return out;
}

}  // namespace skillsynth::cli
