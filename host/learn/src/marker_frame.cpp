#include "skillsynth/host/learn/marker_frame.hpp"

#include <Eigen/Geometry>

namespace skillsynth::host::learn {

kinematics::Pose markerFrame(const Eigen::Vector3d& top, const Eigen::Vector3d& left,
                             const Eigen::Vector3d& right) {
  const Eigen::Vector3d x = (right - left).normalized();
  const Eigen::Vector3d z = x.cross(top - 0.5 * (left + right)).normalized();
  const Eigen::Vector3d y = z.cross(x);
  kinematics::Pose pose = kinematics::Pose::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = y;
  pose.linear().col(2) = z;
  pose.translation() = (top + left + right) / 3.0;
  return pose;
}

Eigen::MatrixXd inBodyFrame(const Eigen::MatrixXd& points_m, const Eigen::MatrixXd& back_top_m,
                            const Eigen::MatrixXd& back_left_m,
                            const Eigen::MatrixXd& back_right_m) {
  Eigen::MatrixXd out(points_m.rows(), 3);
  for (Eigen::Index i = 0; i < points_m.rows(); ++i) {
    const kinematics::Pose body =
        markerFrame(back_top_m.row(i).transpose(), back_left_m.row(i).transpose(),
                    back_right_m.row(i).transpose());
    out.row(i) = (body.inverse() * Eigen::Vector3d(points_m.row(i).transpose())).transpose();
  }
  return out;
}

}  // namespace skillsynth::host::learn
