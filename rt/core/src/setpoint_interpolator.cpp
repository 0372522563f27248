#include "skillsynth/rt/setpoint_interpolator.hpp"

#include <algorithm>

namespace skillsynth::rt {

void SetpointInterpolator::push(const Setpoint& setpoint, std::int64_t arrival_ns) noexcept {
  previous_ = newest_;
  newest_ = setpoint;
  arrival_ns_ = arrival_ns;
  segment_ns_ = 0;
  if (count_ > 0) {
    // Stamps come from the host: two may be up to 2^64 apart, so the
    // difference can overflow; such a pair is no segment.
    std::int64_t interval_ns = 0;
    const bool overflow =
        __builtin_sub_overflow(setpoint.stamp_ns, previous_.stamp_ns, &interval_ns);
    if (!overflow && interval_ns > 0 && interval_ns <= max_segment_ns_) {
      segment_ns_ = interval_ns;
    }
  }
  ++count_;
}

void SetpointInterpolator::clear() noexcept {
  count_ = 0;
  segment_ns_ = 0;
}

bool SetpointInterpolator::sample(std::int64_t now_ns,
                                  std::span<JointReference> out) const noexcept {
  if (count_ == 0) {
    return false;
  }
  const std::size_t n = std::min<std::size_t>(joint_count_, out.size());
  const std::int64_t elapsed_ns = now_ns - arrival_ns_;
  if (mode_ == InterpolationMode::kHold) {
    for (std::size_t i = 0; i < n; ++i) {
      out[i] = {newest_.position_rad[i], newest_.velocity_rad_s[i], newest_.feedforward_a[i]};
    }
    return true;
  }
  if (segment_ns_ == 0 || elapsed_ns >= segment_ns_) {
    for (std::size_t i = 0; i < n; ++i) {
      out[i] = {newest_.position_rad[i], 0.0, newest_.feedforward_a[i]};
    }
    return true;
  }
  const double fraction =
      static_cast<double>(std::max<std::int64_t>(elapsed_ns, 0)) / static_cast<double>(segment_ns_);
  const double inv_segment_s = 1e9 / static_cast<double>(segment_ns_);
  for (std::size_t i = 0; i < n; ++i) {
    const double delta_rad = newest_.position_rad[i] - previous_.position_rad[i];
    const double delta_a = newest_.feedforward_a[i] - previous_.feedforward_a[i];
    out[i] = {previous_.position_rad[i] + fraction * delta_rad, delta_rad * inv_segment_s,
              previous_.feedforward_a[i] + fraction * delta_a};
  }
  return true;
}

}  // namespace skillsynth::rt
