#pragma once
// After every enable the reference starts at the measured position and
// blends into the stream's reference over `ramp_s`:
//   r(t) = q_start + s(u) (r_stream(t) - q_start),  u = (t - t0) / ramp_s,
// with s(u) = 3u^2 - 2u^3 (smoothstep): continuous position and velocity, no
// jump at either end. Its slope is at most 1.5 / ramp_s, so per cycle the
// reference moves at most 1.5 T / ramp_s |r_stream - q_start| plus the
// stream's own change.

#include <algorithm>
#include <cstdint>

#include "skillsynth/rt/joint_reference.hpp"

namespace skillsynth::rt {

class EnableRamp {
 public:
  /// The blend's progress at one instant: s in [0, 1] and ds/dt in 1/s.
  struct Blend {
    double s = 1.0;
    double ds_dt_per_s = 0.0;
  };

  EnableRamp() = default;
  /// `ramp_s` <= 0 means no ramp (the stream applies at once).
  explicit EnableRamp(double ramp_s) noexcept
      : ramp_ns_(ramp_s > 0.0 ? static_cast<std::int64_t>(ramp_s * 1e9) : 0) {}

  /// RT. Starts the blend at RT time `now_ns`.
  void start(std::int64_t now_ns) noexcept {
    start_ns_ = now_ns;
    started_ = true;
  }
  void stop() noexcept { started_ = false; }
  [[nodiscard]] bool started() const noexcept { return started_; }

  /// RT. Progress at `now_ns` (s = 1 once the ramp is over).
  [[nodiscard]] Blend at(std::int64_t now_ns) const noexcept {
    if (ramp_ns_ == 0 || now_ns - start_ns_ >= ramp_ns_) {
      return {};
    }
    const double ramp_s = static_cast<double>(ramp_ns_) * 1e-9;
    const double u =
        std::max(0.0, static_cast<double>(now_ns - start_ns_) / static_cast<double>(ramp_ns_));
    return {u * u * (3.0 - 2.0 * u), 6.0 * u * (1.0 - u) / ramp_s};
  }

  /// Blends from rest at `start_rad` into `target`: position and velocity
  /// follow the blend's product rule; the feed-forward fades in with s.
  [[nodiscard]] static JointReference blend(const Blend& b, double start_rad,
                                            const JointReference& target) noexcept {
    if (b.s >= 1.0) {
      return target;  // exactly the stream once the ramp is over
    }
    const double offset_rad = target.position_rad - start_rad;
    return {start_rad + b.s * offset_rad, b.s * target.velocity_rad_s + b.ds_dt_per_s * offset_rad,
            b.s * target.feedforward_a};
  }

 private:
  std::int64_t ramp_ns_ = 0;
  std::int64_t start_ns_ = 0;
  bool started_ = false;
};

}  // namespace skillsynth::rt
