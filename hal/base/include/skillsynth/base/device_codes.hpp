#pragma once
// Ranges of raw device values: the wrap mask of an N-bit hardware counter and
// the top code of an N-bit A/D converter. The decoders (hal/conversions) and
// every backend that encodes or checks raw values use these, so a counter or
// converter width means the same everywhere.

#include <algorithm>
#include <cstdint>

namespace skillsynth::base {

/// Mask of an N-bit counter: 2^bits - 1 (bits clamped to 1..32, so the shift
/// stays defined whatever a caller passes; a validated config gives 16/24/32).
[[nodiscard]] constexpr std::uint32_t counterMask(unsigned bits) noexcept {
  const unsigned b = std::clamp(bits, 1U, 32U);
  return b >= 32U ? 0xFFFF'FFFFU : ((std::uint32_t{1} << b) - 1U);
}

/// Top code of an N-bit A/D converter, comedi's `maxdata`: 2^bits - 1 (bits
/// clamped to 1..31 so the code fits an int32).
[[nodiscard]] constexpr std::int32_t adcTopCode(unsigned bits) noexcept {
  const unsigned b = std::clamp(bits, 1U, 31U);
  return static_cast<std::int32_t>((std::uint32_t{1} << b) - 1U);
}

}  // namespace skillsynth::base
