#include "skillsynth/host/calib/hand_frame.hpp"

#include <stdexcept>

namespace skillsynth::host::calib {

Eigen::Isometry3d handFrameFromMarkers(const Eigen::Vector3d& origin,
                                       const Eigen::Vector3d& on_x_axis,
                                       const Eigen::Vector3d& in_xy_plane) {
  const Eigen::Vector3d ux = on_x_axis - origin;
  const Eigen::Vector3d uy = in_xy_plane - origin;
  const double scale = std::max(ux.norm(), uy.norm());
  if (ux.norm() <= 1e-9 * std::max(scale, 1.0) || uy.norm() <= 1e-9 * std::max(scale, 1.0)) {
    throw std::invalid_argument("hand frame: two markers coincide");
  }
  const Eigen::Vector3d x = ux.normalized();
  const Eigen::Vector3d z_raw = x.cross(uy);
  // sin of the angle between the two marker directions: below ~0.06 deg the
  // plane is numerically meaningless.
  if (z_raw.norm() / uy.norm() < 1e-3) {
    throw std::invalid_argument("hand frame: the three markers are collinear");
  }
  const Eigen::Vector3d z = z_raw.normalized();
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  frame.linear().col(0) = x;
  frame.linear().col(1) = z.cross(x);
  frame.linear().col(2) = z;
  frame.translation() = origin;
  return frame;
}

Eigen::Vector3d toHandFrame(const Eigen::Isometry3d& T_world_hand, const Eigen::Vector3d& p_world) {
  return T_world_hand.inverse() * p_world;
}

}  // namespace skillsynth::host::calib
