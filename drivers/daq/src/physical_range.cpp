#include "skillsynth/drivers/daq/physical_range.hpp"

#include <cmath>
#include <limits>

namespace skillsynth::drivers::daq {

double toPhysical(const PhysicalRange& range, std::uint32_t code) noexcept {
  if (range.maxdata == 0) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  double x = code;
  x /= range.maxdata;
  x *= (range.max - range.min);
  x += range.min;
  return x;
}

std::uint32_t fromPhysical(const PhysicalRange& range, double value) noexcept {
  if (range.maxdata == 0) {
    return 0;
  }
  const double v = std::isnan(value) ? 0.0 : value;
  const double s = (v - range.min) / (range.max - range.min) * range.maxdata;
  // Negated comparisons so a NaN from a degenerate range (max == min) clamps too.
  if (!(s >= 0.0)) {
    return 0;
  }
  if (s > range.maxdata) {
    return range.maxdata;
  }
  return static_cast<std::uint32_t>(std::floor(s + 0.5));
}

bool isSaturated(const PhysicalRange& range, std::uint32_t code) noexcept {
  return code == 0 || code >= range.maxdata;
}

}  // namespace skillsynth::drivers::daq
