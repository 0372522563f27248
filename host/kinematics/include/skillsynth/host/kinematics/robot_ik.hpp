#pragma once
// One IK entry point over the three kinematic models, as the `ik` command and
// the teleoperation path use it: a UR arm (closed form, nearest solution to
// the seed; position-only targets fall back to the numerical solver), any
// other chain (Levenberg-Marquardt), or one Gifu finger (lookup table +
// refinement) or the thumb (DLS, position only). Building a finger solver
// builds its table (about 0.2 s at full size). Non-RT host code; a const
// RobotIk may be shared by threads.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "skillsynth/host/kinematics/chain_ik.hpp"
#include "skillsynth/host/kinematics/finger_ik_table.hpp"
#include "skillsynth/host/kinematics/kinematics_config.hpp"
#include "skillsynth/host/kinematics/pose.hpp"

namespace skillsynth::host::kinematics {

struct IkAnswer {
  Eigen::VectorXd q_rad;                   ///< the chosen solution (best effort if unreachable)
  std::vector<Eigen::VectorXd> all_q_rad;  ///< UR: every closed-form solution within limits
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;  ///< 0 for position-only targets
  bool reachable = false;              ///< errors within tolerance
  std::size_t table_index = 0;         ///< finger: nearest table entry
};

class RobotIk {
 public:
  /// `part`: for a Gifu hand, the finger name (index, middle, ring, little,
  /// thumb); empty for an arm. Throws InputError for an unknown finger, a
  /// finger on an arm or no finger on a hand.
  /// What the part is built for: kForwardOnly skips a finger's IK table
  /// (0.2 s and 12 MB per finger), for callers that only need forward();
  /// solve() then throws std::logic_error.
  enum class Use { kSolve, kForwardOnly };

  RobotIk(const RobotKinematics& robot, const std::string& part, Use use = Use::kSolve);
  ~RobotIk();
  RobotIk(const RobotIk&) = delete;
  RobotIk& operator=(const RobotIk&) = delete;

  /// Actuated joint names (finger: f_abd, f_prox, f_mid; f_dist follows f_mid).
  [[nodiscard]] const std::vector<std::string>& jointNames() const { return names_; }
  [[nodiscard]] int dof() const { return static_cast<int>(names_.size()); }
  /// A neutral seed: mid-range, or 0 where 0 is within the limits.
  [[nodiscard]] Eigen::VectorXd defaultSeed() const;
  /// Table build time (s), 0 when there is no table.
  [[nodiscard]] double tableBuildSeconds() const;
  [[nodiscard]] std::size_t tableMemoryBytes() const;

  /// Solves for `target` (world / hand frame, m). `seed` (size dof()) picks the
  /// UR branch and starts the iterative solvers; nullptr = default seed (the
  /// finger then starts from the table). Throws InputError when the target has
  /// an orientation a finger cannot take, or the seed has the wrong size.
  [[nodiscard]] IkAnswer solve(const Target& target, const Eigen::VectorXd* seed) const;

  /// Solves from `seed` without leaving its neighbourhood: the iterative
  /// solvers make no random restart (UR closed form: the nearest solution, as
  /// solve). A failure here means the branch `seed` is on does not reach the
  /// target from there; continuity checks use it to follow one branch.
  [[nodiscard]] IkAnswer solveLocal(const Target& target, const Eigen::VectorXd& seed) const;

  /// Forward kinematics of the solved part: T_world_tool (fingertip: position only).
  [[nodiscard]] Pose forward(const Eigen::VectorXd& q_rad) const;

 private:
  struct Impl;
  [[nodiscard]] IkAnswer solveWith(const Target& target, const Eigen::VectorXd* seed,
                                   bool restarts) const;
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> names_;
};

}  // namespace skillsynth::host::kinematics
