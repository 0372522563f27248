#include "skillsynth/host/learn/embodiment_map.hpp"

#include <algorithm>
#include <stdexcept>

namespace skillsynth::host::learn {

PoseTrajectory applyEmbodimentMap(const PoseTrajectory& demo,
                                  const EmbodimentParameters& parameters) {
  PoseTrajectory out;
  out.t_s = demo.t_s;
  if (demo.poses.empty()) {
    return out;
  }
  const Eigen::Matrix3d r =
      kinematics::poseFromRpy(Eigen::Vector3d::Zero(), parameters.euler_rad).linear();
  const Eigen::Vector3d p0 = demo.poses.front().translation();
  out.poses.reserve(demo.poses.size());
  for (const auto& pose : demo.poses) {
    kinematics::Pose mapped = kinematics::Pose::Identity();
    mapped.translation() = parameters.offset_m + parameters.scale * (r * (pose.translation() - p0));
    mapped.linear() = r * pose.linear();
    out.poses.push_back(mapped);
  }
  return out;
}

Eigen::MatrixXd meanFilter(const Eigen::MatrixXd& samples, int window) {
  if (window < 1 || window % 2 == 0) {
    throw std::invalid_argument("mean filter: the window must be a positive odd number");
  }
  const auto n = samples.rows();
  Eigen::MatrixXd out(n, samples.cols());
  const Eigen::Index half = window / 2;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index h = std::min({half, i, n - 1 - i});
    out.row(i) = samples.middleRows(i - h, 2 * h + 1).colwise().mean();
  }
  return out;
}

Eigen::MatrixXd positions(const PoseTrajectory& trajectory) {
  Eigen::MatrixXd p(static_cast<Eigen::Index>(trajectory.size()), 3);
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    p.row(static_cast<Eigen::Index>(i)) = trajectory.poses[i].translation().transpose();
  }
  return p;
}

}  // namespace skillsynth::host::learn
