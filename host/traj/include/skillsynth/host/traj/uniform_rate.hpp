#pragma once
// `prepare` assumes a constant sample rate (issue 5): a kick is a change per
// sample, and the time warp maps input samples to output samples. A recording
// with a gap or jitter is refused, or resampled when asked.
//
// Non-RT only.

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace skillsynth::host::traj {

/// Largest deviation of one sample interval from the median interval, as a
/// fraction of it, still taken as uniform: covers time stamps printed with a
/// few decimals (1 ms rounding at 30 Hz is 3 %), not a dropped frame (100 %)
/// or a doubled one (50 %).
inline constexpr double kUniformTolerance = 0.25;

struct RateCheck {
  double rate_hz = 0.0;   ///< n / (t_n - t_0): the mean rate
  double period_s = 0.0;  ///< the median interval
  /// First sample i whose interval t_i - t_(i-1) deviates from period_s by
  /// more than the tolerance.
  std::optional<Eigen::Index> first_irregular;
  double interval_s = 0.0;  ///< that sample's interval (0 when uniform)
};

/// Checks that t_s (strictly increasing, at least two samples) has a constant
/// sample interval. Intervals rather than offsets from a grid, so a dropped
/// frame is reported at the sample where it happened. Throws
/// std::invalid_argument for fewer than two samples.
[[nodiscard]] RateCheck checkUniformRate(const std::vector<double>& t_s,
                                         double tolerance = kUniformTolerance);

/// Median sample interval, seconds (the rate a resampling should keep).
[[nodiscard]] double medianInterval(const std::vector<double>& t_s);

/// Linear interpolation of `values` (samples x joints) onto t_0 + k * period_s
/// for every such time up to t_n. Returns the new times in `t_out`.
[[nodiscard]] Eigen::MatrixXd resampleUniform(const std::vector<double>& t_s,
                                              const Eigen::MatrixXd& values, double period_s,
                                              std::vector<double>& t_out);

}  // namespace skillsynth::host::traj
