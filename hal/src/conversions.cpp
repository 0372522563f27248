#include "skillsynth/hal/conversions.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "skillsynth/base/device_codes.hpp"

namespace skillsynth::hal {
namespace {

// Counter widths outside 1..32 cannot come from a validated config; clamp so
// the shifts below stay defined whatever the caller passes.
constexpr unsigned clampBits(unsigned bits) noexcept {
  return std::clamp(bits, 1U, 32U);
}

using base::counterMask;

// Interprets the low `bits` of `value` as a two's complement number.
constexpr std::int64_t signExtend(std::uint32_t value, unsigned bits) noexcept {
  const unsigned b = clampBits(bits);
  const std::int64_t modulus = std::int64_t{1} << b;
  const auto v = static_cast<std::int64_t>(value & counterMask(b));
  return v >= modulus / 2 ? v - modulus : v;
}

double radPerCountOf(const EncoderConfig& config) noexcept {
  const double sign = config.sign < 0 ? -1.0 : 1.0;
  return sign * 2.0 * std::numbers::pi / (config.counts_per_rev * config.gear_ratio);
}

std::int32_t adcTopCode(const AdcConfig& config) noexcept {
  return base::adcTopCode(config.bits);
}

double adcVoltsPerCode(const AdcConfig& config) noexcept {
  return (config.volts_max - config.volts_min) / static_cast<double>(adcTopCode(config));
}

}  // namespace

EncoderDecoder::EncoderDecoder(const EncoderConfig& config) noexcept
    : config_(config),
      rad_per_count_(radPerCountOf(config)),
      mask_(counterMask(config.counter_bits)) {}

void EncoderDecoder::reset(std::uint32_t counts) noexcept {
  last_counts_ = counts & mask_;
  accumulated_ = signExtend(last_counts_, config_.counter_bits);
}

double EncoderDecoder::update(std::uint32_t counts) noexcept {
  const std::uint32_t now = counts & mask_;
  // Unsigned subtraction is modulo 2^32; masking makes it modulo 2^bits, and
  // sign extension picks the shorter way round (the wrap-around case).
  const std::uint32_t diff = (now - last_counts_) & mask_;
  accumulated_ += signExtend(diff, config_.counter_bits);
  last_counts_ = now;
  return positionRad();
}

double EncoderDecoder::positionRad() const noexcept {
  return config_.offset_rad + static_cast<double>(accumulated_) * rad_per_count_;
}

double EncoderDecoder::radPerCount() const noexcept {
  return rad_per_count_;
}

std::uint32_t countsFromJointRad(const EncoderConfig& config, double position_rad) noexcept {
  const double counts = (position_rad - config.offset_rad) / radPerCountOf(config);
  if (!std::isfinite(counts)) {
    return 0;
  }
  // Beyond +-2^62 counts the angle is meaningless; the clamp keeps llround defined.
  constexpr double kLimit = 4.6e18;
  const std::int64_t whole = std::llround(std::clamp(counts, -kLimit, kLimit));
  // Two's complement wrap to the counter width, as the hardware does.
  return static_cast<std::uint32_t>(static_cast<std::uint64_t>(whole)) &
         counterMask(config.counter_bits);
}

double currentFromAdcCode(const AdcConfig& config, std::int32_t code) noexcept {
  const double volts = config.volts_min + static_cast<double>(code) * adcVoltsPerCode(config);
  return config.offset_a + config.amps_per_volt * volts;
}

std::int32_t adcCodeFromCurrent(const AdcConfig& config, double current_a) noexcept {
  const std::int32_t top = adcTopCode(config);
  const double volts = (current_a - config.offset_a) / config.amps_per_volt;
  const double code = (volts - config.volts_min) / adcVoltsPerCode(config);
  if (std::isnan(code)) {
    return 0;
  }
  // Clamp before converting: the converter saturates, and so must the cast.
  const double clamped = std::clamp(std::round(code), 0.0, static_cast<double>(top));
  return static_cast<std::int32_t>(clamped);
}

bool isAdcSaturated(const AdcConfig& config, std::int32_t code) noexcept {
  return code <= 0 || code >= adcTopCode(config);
}

double outputFromCurrent(const OutputConfig& config, double current_a) noexcept {
  const double raw = current_a * config.units_per_amp;
  // A NaN command must never reach a DAC: treat it as "no command" (zero).
  const double value = std::isnan(raw) ? 0.0 : raw;
  // min/max rather than std::clamp: clamp is undefined if a bad config has min > max.
  return std::min(std::max(value, config.min), config.max);
}

double currentFromOutput(const OutputConfig& config, double output) noexcept {
  return output / config.units_per_amp;
}

}  // namespace skillsynth::hal
