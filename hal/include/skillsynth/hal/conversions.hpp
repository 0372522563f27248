#pragma once
// Raw device units <-> SI, per actuator. Both directions: the RT loop decodes,
// the bench mock encodes. All functions are noexcept and allocation-free.

#include <cstdint>

#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::hal {

/// Decodes a wrapping hardware counter into a continuous joint angle.
/// The counter may wrap (16/24/32 bits); consecutive reads must differ by less
/// than half the counter range, which at 500 Hz is never a limit in practice.
class EncoderDecoder {
 public:
  explicit EncoderDecoder(const EncoderConfig& config) noexcept;

  /// Sets the reference: `counts` now reads as the angle its raw value implies
  /// (offset_rad + sign * counts / (counts_per_rev * gear_ratio) * 2 pi).
  void reset(std::uint32_t counts) noexcept;

  /// Accumulates the signed difference to the previous read (modulo 2^bits)
  /// and returns the joint angle in rad.
  [[nodiscard]] double update(std::uint32_t counts) noexcept;

  /// Joint angle of the last update/reset, rad.
  [[nodiscard]] double positionRad() const noexcept;
  /// Joint radians per count.
  [[nodiscard]] double radPerCount() const noexcept;

 private:
  EncoderConfig config_;
  double rad_per_count_;
  std::uint32_t mask_;
  std::uint32_t last_counts_ = 0;
  std::int64_t accumulated_ = 0;  // unwrapped count
};

/// Raw counter value (wrapped to the counter's bits) for a joint angle: the
/// inverse of a freshly reset decoder. Used by the mock plant.
[[nodiscard]] std::uint32_t countsFromJointRad(const EncoderConfig& config,
                                               double position_rad) noexcept;

/// A/D code -> motor current, A.
[[nodiscard]] double currentFromAdcCode(const AdcConfig& config, std::int32_t code) noexcept;
/// Motor current -> A/D code, clamped to the converter's range (saturation).
[[nodiscard]] std::int32_t adcCodeFromCurrent(const AdcConfig& config, double current_a) noexcept;
/// True when `code` is at either end of the converter's range.
[[nodiscard]] bool isAdcSaturated(const AdcConfig& config, std::int32_t code) noexcept;

/// Current command, A -> output units (DAC volts / drive units), saturated to [min, max].
[[nodiscard]] double outputFromCurrent(const OutputConfig& config, double current_a) noexcept;
/// Output units -> the current they command, A (no saturation).
[[nodiscard]] double currentFromOutput(const OutputConfig& config, double output) noexcept;

}  // namespace skillsynth::hal
