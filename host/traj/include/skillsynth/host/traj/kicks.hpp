#pragma once
// Step 2 of `prepare` (issue 5, in time since issue 9): the "kicks", sudden
// joint changes with which the operator injects energy into the balls.
// Smoothing would wash them out, so they are found on the raw tape, taken out
// of it before the fit, and added back on the smooth curve.
//
// A kick is a rise (or fall) faster than the threshold per tape cycle. Its
// increment is what the rise adds to the smooth motion: the tape over the rise
// minus the slope it had just before, so that the tape without the increment
// runs on at that slope and the smoothing sees no jump to smear.
//
// Non-RT only.

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace skillsynth::host::traj {

/// One kick of one joint: a rise from input sample `start_sample` to `sample`.
struct Kick {
  Eigen::Index joint = 0;           ///< column of the joint
  Eigen::Index start_sample = 0;    ///< last sample before the rise
  Eigen::Index sample = 0;          ///< last sample of the rise (> start_sample)
  double before_rad = 0.0;          ///< theta_j(start_sample)
  double at_rad = 0.0;              ///< theta_j(sample)
  std::optional<double> after_rad;  ///< theta_j(sample + 1), if it exists
  double duration_s = 0.0;          ///< of the rise, (sample - start_sample) / rate
  double slope_rad_s = 0.0;         ///< of the tape just before the rise
  /// The increment at each sample of the rise, start_sample .. sample:
  /// theta_j minus theta_j(start_sample) minus the slope's share; the first
  /// entry is 0, the last is amplitudeRad().
  Eigen::VectorXd increment_rad;

  /// The change the tape makes over the rise, theta_j(sample) - theta_j(start_sample).
  [[nodiscard]] double changeRad() const { return at_rad - before_rad; }
  /// The kick's own part of that change (the slope's share taken out).
  [[nodiscard]] double amplitudeRad() const {
    return increment_rad.size() > 0 ? increment_rad[increment_rad.size() - 1] : 0.0;
  }
  /// The increment `offset_s` seconds after the rise began: 0 before, the
  /// recorded shape (linearly interpolated) during, the amplitude after.
  [[nodiscard]] double incrementAt(double offset_s) const;
};

/// Kick detection, thresholds per cycle of `cycle_rate_hz`.
struct KickDetection {
  double threshold_rad = 0.0;   ///< a change per cycle above this is a kick
  double rate_hz = 0.0;         ///< the tape's sample rate
  double cycle_rate_hz = 30.0;  ///< the rate the threshold is stated at
};

/// Every kick of `values_rad` (samples x joints at a uniform rate), ordered by
/// `sample`, then joint. A kick is a run of samples whose change over one
/// cycle exceeds the threshold with one sign; its rise spans the samples of
/// the run's cycles that change faster than the threshold speed. At a tape
/// rate equal to the cycle rate this is the study's rule: one kick per sample
/// i with |theta(i) - theta(i-1)| > threshold, rising from i - 1 to i.
/// Throws std::invalid_argument for rates or a threshold not > 0.
[[nodiscard]] std::vector<Kick> detectKicks(const Eigen::MatrixXd& values_rad,
                                            const KickDetection& detection);

/// The tape without the kicks' increments (each joint: every increment of its
/// kicks subtracted from the rise on, the amplitude from the rise's end on).
[[nodiscard]] Eigen::MatrixXd withoutKicks(const Eigen::MatrixXd& values_rad,
                                           const std::vector<Kick>& kicks);

/// Largest |theta_j(i) - theta_j(i-1)| of each joint (0 for fewer than two
/// samples); with `wrap`, the change from the last sample back to the first
/// counts too, as in looped playback.
[[nodiscard]] Eigen::VectorXd maxPerCycleChange(const Eigen::MatrixXd& values_rad,
                                                bool wrap = false);

}  // namespace skillsynth::host::traj
