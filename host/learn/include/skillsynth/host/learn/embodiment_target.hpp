#pragma once
// A robot as the embodiment mapping sees it: its kinematic chain (UR closed
// form or any DH chain with the numerical IK), its capsule self-collision
// model, and the joint limits the mapped trajectory is checked against. All
// from one robot description (config/*.yaml). Non-RT host code.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "skillsynth/host/kinematics/kinematics_config.hpp"
#include "skillsynth/host/learn/capsule_model.hpp"

namespace skillsynth::host::learn {

struct EmbodimentTarget {
  kinematics::RobotKinematics kinematics;  ///< model kUr or kChain
  CapsuleModel capsules;
  std::vector<std::string> joint_names;
  /// Per joint; empty when the description has none (then not checked). Velocity
  /// from the HAL actuators' `limits.velocity_max_rad_s`, acceleration from
  /// `kinematics.acceleration_max_rad_s2` (a list, one per joint).
  Eigen::VectorXd velocity_max_rad_s;
  Eigen::VectorXd acceleration_max_rad_s2;
  /// Sum of the DH link lengths |a| + |d| (m): a bound on the reach.
  double reach_m = 0.0;
  /// Optional `kinematics: embodiment:` section of the description:
  /// `seed_rad` (one per joint) starts the IK of a trajectory's first pose in
  /// place of the neutral seed; `tool_rotvec_rad` is the fixed tool
  /// orientation (rotation vector, robot base frame) that `embody` and
  /// `learn` give every pose unless told otherwise. Both matter for a chain
  /// solved numerically: the iiwa 7's seed (arm bent forward, flange down)
  /// and tool (pi about y) keep A7 mid-range, where (pi, 0, 0) would put it
  /// 0.17 rad from its limit.
  Eigen::VectorXd seed_rad;
  bool tool_rotvec_given = false;
  Eigen::Vector3d tool_rotvec_rad{3.141592653589793, 0.0, 0.0};

  [[nodiscard]] int dof() const { return kinematics.chain.dof(); }
  [[nodiscard]] const std::string& name() const { return kinematics.name; }
};

/// Loads a target. Throws InputError naming file:line for a bad description or
/// a robot that is not an arm (a Gifu hand).
[[nodiscard]] EmbodimentTarget loadEmbodimentTarget(const std::string& path);

/// Inverse kinematics along a pose trajectory, each sample seeded by the
/// previous solution (the first by `seed`): the UR closed form (nearest
/// solution within limits) or Levenberg-Marquardt with a few restarts.
class TrajectoryIk {
 public:
  /// `max_restarts`: random restarts of the numerical IK per pose after the
  /// seeded attempt; `first_pose_restarts`: those of the first pose of a
  /// trajectory (solveFirst), which starts from the neutral seed rather than
  /// from a neighbouring solution.
  TrajectoryIk(const EmbodimentTarget& target, int max_restarts, int first_pose_restarts = 0);
  ~TrajectoryIk();
  TrajectoryIk(const TrajectoryIk&) = delete;
  TrajectoryIk& operator=(const TrajectoryIk&) = delete;

  /// A neutral seed for the first pose: the description's `embodiment:
  /// seed_rad` when given, else UR: elbow up, wrist down; chain: 0 or mid-range.
  [[nodiscard]] Eigen::VectorXd defaultSeed() const;
  /// Solves pose `target` from `seed`; `q` gets the solution (best effort when
  /// unreachable); returns true when reached within tolerance.
  bool solve(const kinematics::Pose& target, const Eigen::VectorXd& seed, Eigen::VectorXd& q) const;
  /// The first pose of a trajectory: from the neutral seed, then (chain) with
  /// the larger number of restarts. A pose the neutral seed misses is often
  /// reachable from elsewhere; without this, a candidate whose first pose is
  /// missed seeds every later pose from the neutral posture too and the whole
  /// candidate may score as unreachable (iiwa 7, docs/learning.md).
  bool solveFirst(const kinematics::Pose& target, Eigen::VectorXd& q) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace skillsynth::host::learn
