#pragma once
// Joint velocity from encoder positions: the backward difference
// (q_k - q_{k-1}) / T through a first-order low-pass. The pole is discretised
// exactly (zero-order hold on the difference): alpha = 1 - exp(-2 pi fc T),
// so the filter's step response after k cycles is exactly 1 - (1 - alpha)^k.

#include <cmath>
#include <numbers>

namespace skillsynth::rt {

class VelocityFilter {
 public:
  VelocityFilter() = default;

  /// `cutoff_hz` > 0 and `period_s` > 0 (validated by the caller at set-up).
  VelocityFilter(double cutoff_hz, double period_s) noexcept
      : alpha_(alphaFor(cutoff_hz, period_s)), inv_period_s_(1.0 / period_s) {}

  /// The smoothing factor 1 - exp(-2 pi fc T) of a cut-off `cutoff_hz` sampled every `period_s`.
  [[nodiscard]] static double alphaFor(double cutoff_hz, double period_s) noexcept {
    return 1.0 - std::exp(-2.0 * std::numbers::pi * cutoff_hz * period_s);
  }

  /// RT. Restarts at rest at `position_rad` (first read, no history).
  void reset(double position_rad) noexcept {
    last_position_rad_ = position_rad;
    velocity_rad_s_ = 0.0;
  }

  /// RT. Takes this cycle's position, rad; returns the filtered velocity, rad/s.
  double update(double position_rad) noexcept {
    return updateDifference(position_rad, inv_period_s_);
  }

  /// RT. As update(), over `elapsed_s` > 0 since the previous position (a
  /// late read, or missed periods): the difference is divided by the time it
  /// really spans, so lateness does not fake a velocity spike. The smoothing
  /// factor stays the nominal period's.
  double update(double position_rad, double elapsed_s) noexcept {
    return updateDifference(position_rad, 1.0 / elapsed_s);
  }

  [[nodiscard]] double velocityRadS() const noexcept { return velocity_rad_s_; }
  [[nodiscard]] double alpha() const noexcept { return alpha_; }

 private:
  double updateDifference(double position_rad, double inv_elapsed_s) noexcept {
    const double raw_rad_s = (position_rad - last_position_rad_) * inv_elapsed_s;
    last_position_rad_ = position_rad;
    velocity_rad_s_ += alpha_ * (raw_rad_s - velocity_rad_s_);
    return velocity_rad_s_;
  }

  double alpha_ = 1.0;
  double inv_period_s_ = 1.0;
  double last_position_rad_ = 0.0;
  double velocity_rad_s_ = 0.0;
};

}  // namespace skillsynth::rt
