#include "skillsynth/host/kinematics/pose.hpp"

#include <cmath>
#include <sstream>
#include <vector>

#include "skillsynth/host/input_error.hpp"

namespace skillsynth::host::kinematics {

Eigen::Matrix3d rotationFromVector(const Eigen::Vector3d& rotvec_rad) {
  const double angle = rotvec_rad.norm();
  if (angle < 1e-12) {
    return Eigen::Matrix3d::Identity();
  }
  return Eigen::AngleAxisd(angle, rotvec_rad / angle).toRotationMatrix();
}

Eigen::Vector3d rotationVector(const Eigen::Matrix3d& rotation) {
  const Eigen::AngleAxisd aa(rotation);
  return aa.axis() * aa.angle();
}

Pose poseFromRotationVector(const Eigen::Vector3d& position_m, const Eigen::Vector3d& rotvec_rad) {
  Pose pose = Pose::Identity();
  pose.linear() = rotationFromVector(rotvec_rad);
  pose.translation() = position_m;
  return pose;
}

Pose poseFromRpy(const Eigen::Vector3d& position_m, const Eigen::Vector3d& rpy_rad) {
  Pose pose = Pose::Identity();
  pose.linear() = (Eigen::AngleAxisd(rpy_rad.z(), Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(rpy_rad.y(), Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(rpy_rad.x(), Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  pose.translation() = position_m;
  return pose;
}

double rotationDistance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  // acos of the trace loses precision near 0; the angle-axis of the relative
  // rotation does not.
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

Target parseTarget(const std::string& text, const std::string& what) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < item.size() && item[used] == ' ') {
      ++used;
    }
    if (item.empty() || used != item.size() || !std::isfinite(value)) {
      throw InputError(
          (what + ": '").append(item).append("' is not a number in '").append(text).append("'"));
    }
    values.push_back(value);
  }
  if (values.size() != 3 && values.size() != 6) {
    throw InputError(what + ": expected x,y,z or x,y,z,rx,ry,rz (m, rad), got '" + text + "'");
  }
  Target target;
  target.has_orientation = values.size() == 6;
  const Eigen::Vector3d position(values[0], values[1], values[2]);
  const Eigen::Vector3d rotvec = target.has_orientation
                                     ? Eigen::Vector3d(values[3], values[4], values[5])
                                     : Eigen::Vector3d::Zero();
  target.pose = poseFromRotationVector(position, rotvec);
  return target;
}

}  // namespace skillsynth::host::kinematics
