#pragma once
// Tracking error per actuator, accumulated in fixed memory on the RT thread:
// the interpolated reference in force minus the measured position, over the
// cycles the supervisor is ENABLED (the enable ramp included: it is part of
// what the loop is asked to follow).

#include <cmath>
#include <cstdint>

#include "skillsynth/hal/joint_types.hpp"
#include "skillsynth/rt/controller_channels.hpp"

namespace skillsynth::rt {

struct JointTrackingError {
  double rms_rad = 0.0;
  double max_abs_rad = 0.0;
};

class TrackingError {
 public:
  /// RT thread. Adds one cycle's error when `state.state` is ENABLED.
  void record(const StateSample& state) noexcept {
    if (state.state != SafetyState::kEnabled) {
      return;
    }
    const std::uint32_t n = state.joint_count < hal::kMaxJoints
                                ? state.joint_count
                                : static_cast<std::uint32_t>(hal::kMaxJoints);
    joint_count_ = n;
    for (std::uint32_t j = 0; j < n; ++j) {
      const double e = state.reference_rad[j] - state.position_rad[j];
      sum_sq_[j] += e * e;
      const double a = std::fabs(e);
      if (a > max_abs_[j]) {
        max_abs_[j] = a;
      }
    }
    ++samples_;
  }

  /// Cycles that were counted (ENABLED).
  [[nodiscard]] std::uint64_t samples() const noexcept { return samples_; }
  [[nodiscard]] std::uint32_t jointCount() const noexcept { return joint_count_; }

  /// RMS and max |error| of actuator `j`; zeros when nothing was counted.
  [[nodiscard]] JointTrackingError joint(std::uint32_t j) const noexcept {
    if (samples_ == 0 || j >= hal::kMaxJoints) {
      return {};
    }
    return JointTrackingError{std::sqrt(sum_sq_[j] / static_cast<double>(samples_)), max_abs_[j]};
  }

 private:
  hal::JointVector sum_sq_{};
  hal::JointVector max_abs_{};
  std::uint64_t samples_ = 0;
  std::uint32_t joint_count_ = 0;
};

}  // namespace skillsynth::rt
