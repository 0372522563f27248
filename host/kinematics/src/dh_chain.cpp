#include "skillsynth/host/kinematics/dh_chain.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace skillsynth::host::kinematics {

DhChain::DhChain(std::vector<DhJoint> joints, const Pose& T_world_base, const Pose& T_flange_tool)
    : joints_(std::move(joints)), base_(T_world_base), tool_(T_flange_tool) {
  if (joints_.empty() || joints_.size() > static_cast<std::size_t>(kMaxChainDof)) {
    throw std::invalid_argument("a chain needs 1 to " + std::to_string(kMaxChainDof) + " joints");
  }
  lower_.resize(dof());
  upper_.resize(dof());
  for (int i = 0; i < dof(); ++i) {
    const DhJoint& j = joints_[static_cast<std::size_t>(i)];
    if (!(j.min_rad <= j.max_rad)) {
      throw std::invalid_argument("joint " + j.name + ": min above max");
    }
    lower_[i] = j.min_rad;
    upper_[i] = j.max_rad;
    cos_alpha_.push_back(std::cos(j.alpha_rad));
    sin_alpha_.push_back(std::sin(j.alpha_rad));
  }
}

Pose DhChain::link(int i, double q_rad) const {
  const auto k = static_cast<std::size_t>(i);
  const DhJoint& joint = joints_[k];
  const double theta = q_rad + joint.theta_offset_rad;
  const double ct = std::cos(theta);
  const double st = std::sin(theta);
  const double ca = cos_alpha_[k];
  const double sa = sin_alpha_[k];
  Pose out = Pose::Identity();
  out.matrix() << ct, -st * ca, st * sa, joint.a_m * ct,  //
      st, ct * ca, -ct * sa, joint.a_m * st,              //
      0.0, sa, ca, joint.d_m,                             //
      0.0, 0.0, 0.0, 1.0;
  return out;
}

Pose DhChain::linkTransform(const DhJoint& joint, double q_rad) {
  const double theta = q_rad + joint.theta_offset_rad;
  const double ct = std::cos(theta);
  const double st = std::sin(theta);
  const double ca = std::cos(joint.alpha_rad);
  const double sa = std::sin(joint.alpha_rad);
  Pose link = Pose::Identity();
  link.matrix() << ct, -st * ca, st * sa, joint.a_m * ct,  //
      st, ct * ca, -ct * sa, joint.a_m * st,               //
      0.0, sa, ca, joint.d_m,                              //
      0.0, 0.0, 0.0, 1.0;
  return link;
}

Pose DhChain::forward(const JointVector& q) const {
  Pose pose = base_;
  for (int i = 0; i < dof(); ++i) {
    pose = pose * link(i, q[i]);
  }
  return pose * tool_;
}

void DhChain::forwardWithJacobian(const JointVector& q, Pose& T_world_tool,
                                  ChainJacobian& jacobian) const {
  const int n = dof();
  jacobian.resize(6, n);
  // Joint i turns about the z axis of frame i-1 (standard DH).
  Eigen::Matrix<Eigen::Vector3d, kMaxChainDof, 1> axis;
  Eigen::Matrix<Eigen::Vector3d, kMaxChainDof, 1> origin;
  Pose pose = base_;
  for (int i = 0; i < n; ++i) {
    axis[i] = pose.linear().col(2);
    origin[i] = pose.translation();
    pose = pose * link(i, q[i]);
  }
  T_world_tool = pose * tool_;
  const Eigen::Vector3d tip = T_world_tool.translation();
  for (int i = 0; i < n; ++i) {
    jacobian.block<3, 1>(0, i) = axis[i].cross(tip - origin[i]);
    jacobian.block<3, 1>(3, i) = axis[i];
  }
}

bool DhChain::withinLimits(const JointVector& q, double tolerance_rad) const {
  for (int i = 0; i < dof(); ++i) {
    if (q[i] < lower_[i] - tolerance_rad || q[i] > upper_[i] + tolerance_rad) {
      return false;
    }
  }
  return true;
}

}  // namespace skillsynth::host::kinematics
