#pragma once
// Forward kinematics of one Gifu Hand finger (index, middle, ring, little):
// abduction about the finger frame's z axis (palm normal, pointing dorsally),
// then three flexion joints about the rotated y axis, the distal one following
// the middle one through a fixed coupling ratio. The finger frame has x along
// the straight finger and its origin on the abduction/proximal-flexion axes;
// positive flexion curls towards the palm (-z). Joint vector: (f_abd, f_prox,
// f_mid), rad. Non-RT host code, no allocation: any thread.

#include <Eigen/Core>
#include <array>

namespace skillsynth::host::kinematics {

struct FingerGeometry {
  std::array<double, 3> link_m{0.050, 0.030, 0.025};  ///< proximal, middle, distal
  double coupling_ratio = 1.0;                        ///< f_dist = ratio * f_mid
  Eigen::Vector3d lower_rad{-0.35, 0.0, 0.0};         ///< abd, prox, mid
  Eigen::Vector3d upper_rad{0.35, 1.57, 1.57};
};

/// Fingertip position (m) in the finger frame for q = (abd, prox, mid) rad.
[[nodiscard]] Eigen::Vector3d fingerTip(const FingerGeometry& geometry, const Eigen::Vector3d& q);

/// Fingertip position and its 3x3 Jacobian d tip / d q (m/rad).
void fingerTipJacobian(const FingerGeometry& geometry, const Eigen::Vector3d& q,
                       Eigen::Vector3d& tip_m, Eigen::Matrix3d& jacobian);

}  // namespace skillsynth::host::kinematics
