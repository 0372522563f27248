#include "skillsynth/host/learn/speed_minima.hpp"

#include <cmath>

namespace skillsynth::host::learn {

std::vector<int> speedMinimaChangePoints(const Eigen::VectorXd& speed, double period_s,
                                         const SpeedMinimaOptions& o) {
  const auto n = static_cast<int>(speed.size());
  std::vector<int> out{0};
  if (n < 2) {
    return out;
  }
  const double threshold = o.fraction_of_peak * speed.maxCoeff();
  const int min_samples = std::max(1, static_cast<int>(std::ceil(o.min_duration_s / period_s)));
  for (int i = 1; i + 1 < n; ++i) {
    // A plateau's first sample stands for it (<= before, < after).
    const bool minimum = speed(i) <= speed(i - 1) && speed(i) < speed(i + 1);
    if (!minimum || speed(i) >= threshold) {
      continue;
    }
    if (i - out.back() >= min_samples) {
      out.push_back(i);
    } else if (out.back() != 0 && speed(i) < speed(out.back())) {
      out.back() = i;
    }
  }
  // The last segment must be long enough too: drop a border too close to the end.
  if (out.back() != 0 && n - 1 - out.back() < min_samples) {
    out.pop_back();
  }
  out.push_back(n - 1);
  return out;
}

}  // namespace skillsynth::host::learn
