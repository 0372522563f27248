#pragma once
// Rigid poses and the conventions used at the edges: rotation vectors (axis
// times angle, the Universal Robots convention) on the command line, roll-pitch-
// yaw in YAML base/tool transforms. Non-RT host code; any thread.

#include <Eigen/Geometry>
#include <string>

namespace skillsynth::host::kinematics {

/// A rigid transform; `T_a_b` maps coordinates in frame b to frame a. Metres.
using Pose = Eigen::Isometry3d;

/// Rotation matrix of a rotation vector (axis * angle, rad).
[[nodiscard]] Eigen::Matrix3d rotationFromVector(const Eigen::Vector3d& rotvec_rad);

/// Rotation vector (axis * angle, rad, angle in [0, pi]) of a rotation matrix.
[[nodiscard]] Eigen::Vector3d rotationVector(const Eigen::Matrix3d& rotation);

/// Pose from a position (m) and a rotation vector (rad).
[[nodiscard]] Pose poseFromRotationVector(const Eigen::Vector3d& position_m,
                                          const Eigen::Vector3d& rotvec_rad);

/// Pose from a position (m) and fixed-axis roll, pitch, yaw (rad): R = Rz(y) Ry(p) Rx(r).
[[nodiscard]] Pose poseFromRpy(const Eigen::Vector3d& position_m, const Eigen::Vector3d& rpy_rad);

/// Angle (rad) of the rotation between two orientations.
[[nodiscard]] double rotationDistance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

/// A target parsed from `x,y,z` (position only) or `x,y,z,rx,ry,rz`.
struct Target {
  Pose pose = Pose::Identity();
  bool has_orientation = false;
};

/// Parses `x,y,z[,rx,ry,rz]` (m, rad). Throws InputError naming `what` on bad text.
[[nodiscard]] Target parseTarget(const std::string& text, const std::string& what);

}  // namespace skillsynth::host::kinematics
