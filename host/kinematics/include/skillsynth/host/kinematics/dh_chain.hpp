#pragma once
// A serial chain of revolute joints in standard Denavit-Hartenberg form:
// A_i = Rz(q_i + theta_offset_i) Tz(d_i) Tx(a_i) Rx(alpha_i), with a fixed base
// transform before the first joint and a tool transform after the last. The
// same description serves the UR arms, the iiwa and the Gifu thumb.
// Non-RT host code; a const chain may be used from several threads.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "skillsynth/host/kinematics/pose.hpp"

namespace skillsynth::host::kinematics {

/// Upper bound on the joints of one chain; vectors have fixed capacity so the
/// solvers never allocate per iteration.
inline constexpr int kMaxChainDof = 8;

using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxChainDof, 1>;
/// Geometric Jacobian in the base frame of the chain: rows 0-2 linear (m/rad),
/// rows 3-5 angular (rad/rad).
using ChainJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxChainDof>;

struct DhJoint {
  std::string name;
  double d_m = 0.0;
  double a_m = 0.0;
  double alpha_rad = 0.0;
  double theta_offset_rad = 0.0;  ///< joint angle 0 of the robot vs DH theta 0
  double min_rad = -3.141592653589793;
  double max_rad = 3.141592653589793;
};

class DhChain {
 public:
  DhChain() = default;
  /// Throws std::invalid_argument on more than kMaxChainDof joints or min > max.
  DhChain(std::vector<DhJoint> joints, const Pose& T_world_base, const Pose& T_flange_tool);

  [[nodiscard]] int dof() const { return static_cast<int>(joints_.size()); }
  [[nodiscard]] const std::vector<DhJoint>& joints() const { return joints_; }
  [[nodiscard]] const Pose& base() const { return base_; }
  [[nodiscard]] const Pose& tool() const { return tool_; }
  [[nodiscard]] const JointVector& lower() const { return lower_; }
  [[nodiscard]] const JointVector& upper() const { return upper_; }

  /// T_world_tool for joint angles q (rad).
  [[nodiscard]] Pose forward(const JointVector& q) const;

  /// T_world_tool and the geometric Jacobian of the tool point in the world frame.
  void forwardWithJacobian(const JointVector& q, Pose& T_world_tool, ChainJacobian& jacobian) const;

  /// True when every angle is within its limits (with tolerance, rad).
  [[nodiscard]] bool withinLimits(const JointVector& q, double tolerance_rad = 1e-9) const;

  /// The standard DH link transform of one joint at angle q (rad).
  [[nodiscard]] static Pose linkTransform(const DhJoint& joint, double q_rad);

 private:
  /// Link transform of joint i with its cached alpha cosine and sine.
  [[nodiscard]] Pose link(int i, double q_rad) const;

  std::vector<DhJoint> joints_;
  std::vector<double> cos_alpha_;  // cached: FK runs in every solver iteration
  std::vector<double> sin_alpha_;
  Pose base_ = Pose::Identity();
  Pose tool_ = Pose::Identity();
  JointVector lower_;
  JointVector upper_;
};

}  // namespace skillsynth::host::kinematics
