#pragma once
// Step 2 of `prepare` (issue 5): the "kicks", sudden per-sample joint changes
// with which the operator injects energy into the balls. Smoothing would wash
// them out, so they are found on the raw tape and put back afterwards.
//
// Non-RT only.

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace skillsynth::host::traj {

/// One kick of one joint at input sample `sample` (>= 1), with the recorded
/// values around it.
struct Kick {
  Eigen::Index joint = 0;           ///< column of the joint
  Eigen::Index sample = 0;          ///< input sample i, the first after the jump
  double before_rad = 0.0;          ///< theta_j(i - 1)
  double at_rad = 0.0;              ///< theta_j(i)
  std::optional<double> after_rad;  ///< theta_j(i + 1), if sample i + 1 exists

  /// The per-cycle change the kick makes, theta_j(i) - theta_j(i - 1).
  [[nodiscard]] double changeRad() const { return at_rad - before_rad; }
};

/// Every (joint, sample) with |theta_j(i) - theta_j(i-1)| > threshold_rad,
/// ordered by sample, then joint. `values_rad` is samples x joints.
[[nodiscard]] std::vector<Kick> detectKicks(const Eigen::MatrixXd& values_rad,
                                            double threshold_rad);

/// Largest |theta_j(i) - theta_j(i-1)| of each joint (0 for fewer than two
/// samples); with `wrap`, the change from the last sample back to the first
/// counts too, as in looped playback.
[[nodiscard]] Eigen::VectorXd maxPerCycleChange(const Eigen::MatrixXd& values_rad,
                                                bool wrap = false);

}  // namespace skillsynth::host::traj
