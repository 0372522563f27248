#pragma once
// One labelled segment carried onto one robot, the step `skillsynth learn`
// repeats for every segment and robot: the embodiment mapping (CMA-ES), and
// when it reaches the robot, the DMP of its joint trajectory, both tool
// paths' average DTW distance to the demonstration, and the joints and DMP
// written to the output folder.

#include <Eigen/Core>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "learn_inputs.hpp"
#include "skillsynth/host/learn/embodiment.hpp"
#include "skillsynth/host/learn/embodiment_plot.hpp"
#include "skillsynth/host/learn/embodiment_target.hpp"
#include "skillsynth/host/learn/hand_pose_trajectory.hpp"

namespace skillsynth::cli {

/// What one segment's transfer onto one robot gave: report.json's row and the tally take it.
struct TransferOutcome {
  bool embodied = false;  ///< false: too short to map, only the failures set
  bool transferred = false;
  std::vector<std::string> failures;  ///< "kind: detail", as the mapping words them
  /// Each failure reason once ("velocity" for any number of joints too fast).
  std::set<std::string> failure_kinds;
  double mapping_s = 0.0;                              ///< the mapping's wall time
  double mapping_cpu_ms = 0.0;                         ///< and this thread's CPU time
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();  ///< the map's offset b
  double average_dtw_m = 0.0;  ///< transferred: the DMP's tool path against the demonstration
  double average_dtw_mapping_m = 0.0;  ///< and the mapping's own tool path
  /// Failed on velocity alone: how much slower it would have to run.
  std::optional<double> time_scale_needed;
  std::optional<host::learn::WorkspacePath> path;  ///< for --plot
};

struct TransferSettings {
  host::learn::EmbodimentOptions embodiment;
  bool plot = false;   ///< keep the segment's workspace path
  std::string output;  ///< folder of the joints CSV and DMP JSON
};

/// Settings of every transfer of a `learn` run: its CMA-ES seed, --free, --plot and -o.
[[nodiscard]] TransferSettings transferSettings(const LearnCliOptions& o,
                                                const FreeMapParameters& free);

/// Holds the demonstration's tool at `target`'s orientation (the
/// description's embodiment: tool_rotvec_rad, else pointing down), the one
/// orientation every mapping keeps.
void holdToolOrientation(host::learn::PoseTrajectory& demo,
                         const host::learn::EmbodimentTarget& target);

/// Maps `demo` (`segment` of its run) onto `target`; a transferred segment's
/// joints and DMP are written as <run>_<index>_<robot>_joints.csv and _dmp.json.
[[nodiscard]] TransferOutcome transferSegment(const LearnSegment& segment,
                                              const host::learn::PoseTrajectory& demo,
                                              const host::learn::EmbodimentTarget& target,
                                              const TransferSettings& settings);

}  // namespace skillsynth::cli
