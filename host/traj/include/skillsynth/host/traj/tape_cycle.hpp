#pragma once
// Thresholds of `prepare` are stated per cycle of a tape rate (the study's
// 4.5 deg per 30 Hz mocap cycle), not per sample of whatever rate a recording
// has (issue 9): at 500 Hz a kick spreads over 17 samples and no single
// sample changes by 4.5 deg. A change "per cycle" is measured over the whole
// number of samples closest to one cycle and scaled to exactly one cycle.
//
// Non-RT only.

#include <Eigen/Core>

namespace skillsynth::host::traj {

/// The rate the study's thresholds are stated at: its mocap tracked at 30 Hz.
inline constexpr double kStudyCycleRateHz = 30.0;

/// How a change per cycle of `cycle_rate_hz` is measured on samples at `rate_hz`.
struct CycleWindow {
  Eigen::Index samples = 1;  ///< w >= 1: samples spanning about one cycle
  /// A change over w samples times `scale` is the change per cycle
  /// (1 when w samples are exactly one cycle).
  double scale = 1.0;

  /// Throws std::invalid_argument unless both rates are finite and > 0.
  [[nodiscard]] static CycleWindow of(double rate_hz, double cycle_rate_hz);
};

/// Largest change per cycle of each joint over `values_rad` (samples x
/// joints at `rate_hz`); with `wrap`, the change across the wrap from the end
/// back to the start counts too (looped playback). 0 for too few samples.
[[nodiscard]] Eigen::VectorXd maxChangePerCycle(const Eigen::MatrixXd& values_rad, double rate_hz,
                                                double cycle_rate_hz, bool wrap = false);

}  // namespace skillsynth::host::traj
