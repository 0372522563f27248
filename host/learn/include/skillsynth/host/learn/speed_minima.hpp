#pragma once
// The baseline segmentation that vMCI is measured against: a border at each
// local minimum of the speed that lies below a fraction of the peak speed,
// no two borders closer than a minimum segment duration (of two close minima
// the lower one is kept). Non-RT host code.

#include <Eigen/Core>
#include <vector>

namespace skillsynth::host::learn {

/// Chosen once, before comparing with the manual segmentation (not tuned on it):
/// a pause between reaching movements drops the hand's speed well below a
/// fifth of its peak, and the shortest labelled movements last about 0.4 s.
inline constexpr double kDefaultMinimaFractionOfPeak = 0.2;
inline constexpr double kDefaultMinimaMinDurationS = 0.3;

struct SpeedMinimaOptions {
  double fraction_of_peak = kDefaultMinimaFractionOfPeak;
  double min_duration_s = kDefaultMinimaMinDurationS;
};

/// Change points (sample indices, ascending): 0, the accepted minima, and the
/// last sample. `period_s` is the sample period of `speed`.
[[nodiscard]] std::vector<int> speedMinimaChangePoints(const Eigen::VectorXd& speed,
                                                       double period_s,
                                                       const SpeedMinimaOptions& options = {});

}  // namespace skillsynth::host::learn
