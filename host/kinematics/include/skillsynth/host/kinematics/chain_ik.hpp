#pragma once
// Numerical inverse kinematics of any DhChain: Levenberg-Marquardt on the
// damped least-squares step, joint limits enforced by projection, random
// restarts inside the limits when an attempt stalls. Position + orientation,
// or position only (the Gifu thumb). Non-RT host code; a const solver may be
// shared by threads (each solve has its own random stream).

#include <cstdint>

#include "skillsynth/host/kinematics/dh_chain.hpp"

namespace skillsynth::host::kinematics {

struct ChainIkOptions {
  bool position_only = false;
  int max_iterations = 100;                 ///< per attempt
  int max_restarts = 50;                    ///< random restarts after the seeded attempt
  double position_tolerance_m = 1e-6;       ///< success: position error below this ...
  double orientation_tolerance_rad = 1e-6;  ///< ... and orientation error below this
  double orientation_weight_m = 0.2;        ///< metres that one radian of error weighs
  std::uint64_t random_seed = 1;            ///< restarts are reproducible
};

struct ChainIkResult {
  JointVector q;         ///< best solution found (rad), within limits
  bool success = false;  ///< both errors under tolerance
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;  ///< 0 when position_only
  int iterations = 0;                  ///< over all attempts
  int attempts = 0;                    ///< 1 + restarts used
};

class ChainIkSolver {
 public:
  ChainIkSolver(const DhChain& chain, const ChainIkOptions& options);

  /// Solves T_world_tool(q) = target starting at `seed` (clamped into limits).
  [[nodiscard]] ChainIkResult solve(const Pose& target, const JointVector& seed) const;

  [[nodiscard]] const DhChain& chain() const { return *chain_; }
  [[nodiscard]] const ChainIkOptions& options() const { return options_; }

 private:
  /// One Levenberg-Marquardt descent from q; returns the iterations used.
  int descend(const Pose& target, JointVector& q, double& position_error_m,
              double& orientation_error_rad) const;

  const DhChain* chain_;
  ChainIkOptions options_;
};

}  // namespace skillsynth::host::kinematics
