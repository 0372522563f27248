#include "skillsynth/host/physics/playback_lead_in.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace skillsynth::host::physics {

void checkLeadIn(const PlaybackLeadIn& lead_in) {
  // 600 s: the longest run the tools play; a ramp longer than the run is a typo.
  if (!std::isfinite(lead_in.seconds) || lead_in.seconds < 0.0 || lead_in.seconds > 600.0) {
    throw std::invalid_argument("lead-in seconds: " + std::to_string(lead_in.seconds) +
                                " is not in [0, 600] s");
  }
  if (!std::isfinite(lead_in.from_rate) || !(lead_in.from_rate > 0.0) || lead_in.from_rate > 1.0) {
    // 0 would never start the tape; above 1 is a rush, not a soft start.
    throw std::invalid_argument("lead-in from rate: " + std::to_string(lead_in.from_rate) +
                                " is not in (0, 1]");
  }
}

double leadInLagS(const PlaybackLeadIn& lead_in) noexcept {
  return lead_in.active() ? 0.5 * lead_in.seconds * (1.0 - lead_in.from_rate) : 0.0;
}

double leadInPhaseS(const PlaybackLeadIn& lead_in, double t_s) noexcept {
  if (!lead_in.active() || t_s <= 0.0) {
    return t_s;
  }
  const double l = lead_in.seconds;
  const double r0 = lead_in.from_rate;
  if (t_s < l) {
    return r0 * t_s + (1.0 - r0) * t_s * t_s / (2.0 * l);
  }
  return t_s - leadInLagS(lead_in);
}

TapeBlend tapeBlendAt(double phase_s, double interval_s, std::size_t n) noexcept {
  TapeBlend b;
  if (n == 0 || !(interval_s > 0.0) || !(phase_s > 0.0)) {
    b.second = n > 1 ? 1 : 0;
    return b;
  }
  const double samples = phase_s / interval_s;
  const double whole = std::floor(samples);
  b.weight = samples - whole;
  if (b.weight >= 1.0) {  // rounding at a sample's edge
    b.weight = 0.0;
  }
  b.first = static_cast<std::size_t>(std::fmod(whole, static_cast<double>(n)));
  b.second = (b.first + 1) % n;
  return b;
}

}  // namespace skillsynth::host::physics
