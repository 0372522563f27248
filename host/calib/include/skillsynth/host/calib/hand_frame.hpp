#pragma once
// The hand reference frame of the Gifu study: three markers on the back of
// the hand give the origin, the x axis (towards the second marker) and the
// x-y plane (containing the third); the axes are orthonormalised
// (Gram-Schmidt), so fingertip markers can be expressed in the hand frame.
// Non-RT host code; any thread.

#include <Eigen/Geometry>

namespace skillsynth::host::calib {

/// T_world_hand from three marker positions (any length unit; the result's
/// translation is in that unit). Throws std::invalid_argument when the markers
/// are repeated or collinear (the frame would be undefined).
[[nodiscard]] Eigen::Isometry3d handFrameFromMarkers(const Eigen::Vector3d& origin,
                                                     const Eigen::Vector3d& on_x_axis,
                                                     const Eigen::Vector3d& in_xy_plane);

/// A point given in the world (marker) frame, expressed in the hand frame.
[[nodiscard]] Eigen::Vector3d toHandFrame(const Eigen::Isometry3d& T_world_hand,
                                          const Eigen::Vector3d& p_world);

}  // namespace skillsynth::host::calib
