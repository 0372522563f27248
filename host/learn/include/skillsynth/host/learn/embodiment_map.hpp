#pragma once
// The BesMan embodiment map of a demonstrated pose trajectory p_t into a
// robot's base frame: rotate by Euler angles theta, scale by s about the first
// pose, then place the first pose at the offset b:
//   position'_t    = b + s R(theta) (position_t - position_0)
//   orientation'_t = R(theta) orientation_t
// with R(theta) = Rz(theta_z) Ry(theta_y) Rx(theta_x) (fixed axes, the
// project's roll-pitch-yaw). Non-RT host code; any thread.

#include <Eigen/Core>
#include <vector>

#include "skillsynth/host/kinematics/pose.hpp"

namespace skillsynth::host::learn {

struct PoseTrajectory {
  std::vector<double> t_s;
  std::vector<kinematics::Pose> poses;  ///< T_frame_hand per sample, metres
  [[nodiscard]] std::size_t size() const { return poses.size(); }
};

struct EmbodimentParameters {
  Eigen::Vector3d euler_rad = Eigen::Vector3d::Zero();  ///< roll, pitch, yaw
  double scale = 1.0;                                   ///< s in [0, 1]
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();   ///< b: where the first pose lands
};

[[nodiscard]] PoseTrajectory applyEmbodimentMap(const PoseTrajectory& demo,
                                                const EmbodimentParameters& parameters);

/// Moving mean over `window` samples (odd; the window shrinks at the ends so
/// the first and last samples keep their neighbours symmetric). Rows = samples.
[[nodiscard]] Eigen::MatrixXd meanFilter(const Eigen::MatrixXd& samples, int window);

/// Positions (samples x 3) of a pose trajectory.
[[nodiscard]] Eigen::MatrixXd positions(const PoseTrajectory& trajectory);

}  // namespace skillsynth::host::learn
