#pragma once
// Closed-form inverse kinematics of the Universal Robots arms (UR3/5/10 and the
// e-Series): six revolute joints with the DH structure UR publishes,
// alpha = (pi/2, 0, 0, pi/2, -pi/2, 0), a = (0, a2, a3, 0, 0, 0),
// d = (d1, 0, 0, d4, d5, d6). The derivation (shoulder from the wrist-centre
// plane, wrist from the z axis of joint 2, elbow as a planar 2R problem) is
// written out in ur_ik.cpp. Non-RT host code, no allocation: any thread.

#include <array>
#include <optional>

#include "skillsynth/host/kinematics/dh_chain.hpp"

namespace skillsynth::host::kinematics {

using UrJoints = Eigen::Matrix<double, 6, 1>;

struct UrSolutions {
  std::array<UrJoints, 8> q;  ///< angles wrapped to (-pi, pi]
  int count = 0;
};

class UrKinematics {
 public:
  /// Throws std::invalid_argument when `chain` does not have the UR structure.
  explicit UrKinematics(const DhChain& chain);

  /// Every closed-form solution of T_world_tool = target (up to 8). When the
  /// wrist is singular (sin q5 = 0), q6 takes `q6_when_singular_rad`.
  [[nodiscard]] UrSolutions solveAll(const Pose& target, double q6_when_singular_rad = 0.0) const;

  /// The solution nearest `seed` (Euclidean in joint space) after moving each
  /// angle by whole turns to be nearest its seed within the joint limits;
  /// nullopt when no solution is inside the limits (or the pose is unreachable).
  [[nodiscard]] std::optional<UrJoints> solveNearest(const Pose& target,
                                                     const UrJoints& seed) const;

  /// Moves each angle of q by whole turns to lie nearest seed within limits;
  /// false when some joint has no turn inside its limits.
  [[nodiscard]] bool fitToLimits(UrJoints& q, const UrJoints& seed) const;

  [[nodiscard]] const DhChain& chain() const { return *chain_; }

 private:
  /// fitToLimits for one joint.
  [[nodiscard]] bool fitJoint(double& angle, double seed, int i) const;

  const DhChain* chain_;
  double d1_ = 0.0;
  double a2_ = 0.0;
  double a3_ = 0.0;
  double d4_ = 0.0;
  double d5_ = 0.0;
  double d6_ = 0.0;
  Pose base_inverse_ = Pose::Identity();
  Pose tool_inverse_ = Pose::Identity();
  bool plain_ = false;  ///< base and tool are the identity: no transform per solve
  std::array<double, 6> lower_{};
  std::array<double, 6> upper_{};
};

}  // namespace skillsynth::host::kinematics
