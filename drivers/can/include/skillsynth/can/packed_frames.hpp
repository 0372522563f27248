#pragma once
// Packed multi-joint frames for hands that put several joints into one frame
// (the Allegro Hand's protocol does this): frame k carries joints 4k .. 4k+3
// as little-endian int16, so 16 joints take four command frames and four
// feedback frames per cycle. Identifiers: base + k. Scales (physical units
// per LSB) come from the robot description's `can.packed` section.

#include <array>
#include <cstdint>
#include <optional>

#include "skillsynth/can/can_frame.hpp"

namespace skillsynth::can {

inline constexpr std::size_t kJointsPerPackedFrame = 4;
inline constexpr std::uint8_t kPackedFrameLength = 8;

using PackedValues = std::array<std::int16_t, kJointsPerPackedFrame>;

[[nodiscard]] CanFrame encodePacked(std::uint32_t id, const PackedValues& values) noexcept;
/// Exactly 8 bytes on the given identifier, classic standard data frame.
[[nodiscard]] std::optional<PackedValues> decodePacked(const CanFrame& frame,
                                                       std::uint32_t id) noexcept;
/// Frame index k when `frame.id` is base + k, k < frames, length 8.
[[nodiscard]] std::optional<std::size_t> packedFrameIndex(const CanFrame& frame, std::uint32_t base,
                                                          std::size_t frames) noexcept;

/// Physical value -> LSB at `scale` units per LSB, rounded and saturated to int16.
[[nodiscard]] std::int16_t toPackedLsb(double value, double scale) noexcept;
[[nodiscard]] inline double fromPackedLsb(std::int16_t lsb, double scale) noexcept {
  return static_cast<double>(lsb) * scale;
}

}  // namespace skillsynth::can
