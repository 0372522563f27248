#pragma once
// A frame from three markers on a rigid part (the hand: Hand top/left/right;
// the body: Back top/left/right): origin the centroid, x from left to right,
// z normal to the markers' plane (x cross (top - mid(left, right)), towards
// the back of the hand or away from the body's front), y = z cross x.
// Non-RT host code.

#include <Eigen/Core>

#include "skillsynth/host/kinematics/pose.hpp"

namespace skillsynth::host::learn {

/// T_world_part from the three markers' positions (metres).
[[nodiscard]] kinematics::Pose markerFrame(const Eigen::Vector3d& top, const Eigen::Vector3d& left,
                                           const Eigen::Vector3d& right);

/// Each row of `points_m` (samples x 3) expressed in the body frame of the
/// same sample, built from the three back markers' tracks (samples x 3 each):
/// R^T (p - o).
[[nodiscard]] Eigen::MatrixXd inBodyFrame(const Eigen::MatrixXd& points_m,
                                          const Eigen::MatrixXd& back_top_m,
                                          const Eigen::MatrixXd& back_left_m,
                                          const Eigen::MatrixXd& back_right_m);

}  // namespace skillsynth::host::learn
