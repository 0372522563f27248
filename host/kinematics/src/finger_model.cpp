#include "skillsynth/host/kinematics/finger_model.hpp"

#include <cmath>

namespace skillsynth::host::kinematics {

void fingerTipJacobian(const FingerGeometry& geometry, const Eigen::Vector3d& q,
                       Eigen::Vector3d& tip_m, Eigen::Matrix3d& jacobian) {
  const double l1 = geometry.link_m[0];
  const double l2 = geometry.link_m[1];
  const double l3 = geometry.link_m[2];
  const double k = geometry.coupling_ratio;
  const double t1 = q[1];
  const double t12 = q[1] + q[2];
  const double t123 = q[1] + (1.0 + k) * q[2];
  const double c1 = std::cos(t1);
  const double s1 = std::sin(t1);
  const double c12 = std::cos(t12);
  const double s12 = std::sin(t12);
  const double c123 = std::cos(t123);
  const double s123 = std::sin(t123);
  // Planar chain in the flexion plane: reach r along the finger, height h
  // (negative towards the palm).
  const double r = l1 * c1 + l2 * c12 + l3 * c123;
  const double h = -(l1 * s1 + l2 * s12 + l3 * s123);
  const double dr_dprox = -(l1 * s1 + l2 * s12 + l3 * s123);
  const double dr_dmid = -(l2 * s12 + (1.0 + k) * l3 * s123);
  const double dh_dprox = -(l1 * c1 + l2 * c12 + l3 * c123);
  const double dh_dmid = -(l2 * c12 + (1.0 + k) * l3 * c123);
  const double ca = std::cos(q[0]);
  const double sa = std::sin(q[0]);
  tip_m << r * ca, r * sa, h;
  jacobian << -r * sa, dr_dprox * ca, dr_dmid * ca,  //
      r * ca, dr_dprox * sa, dr_dmid * sa,           //
      0.0, dh_dprox, dh_dmid;
}

Eigen::Vector3d fingerTip(const FingerGeometry& geometry, const Eigen::Vector3d& q) {
  Eigen::Vector3d tip;
  Eigen::Matrix3d jacobian;
  fingerTipJacobian(geometry, q, tip, jacobian);
  return tip;
}

}  // namespace skillsynth::host::kinematics
