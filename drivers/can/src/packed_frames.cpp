#include "skillsynth/can/packed_frames.hpp"

#include <cmath>

#include "skillsynth/can/cia301.hpp"

namespace skillsynth::can {

CanFrame encodePacked(std::uint32_t id, const PackedValues& values) noexcept {
  CanFrame f = makeFrame(id, kPackedFrameLength);
  for (std::size_t j = 0; j < kJointsPerPackedFrame; ++j) {
    cia301::putU16(&f.data[2 * j], static_cast<std::uint16_t>(values[j]));
  }
  return f;
}

std::optional<PackedValues> decodePacked(const CanFrame& frame, std::uint32_t id) noexcept {
  if (frame.isError() || frame.isExtended() || frame.isRemote() || frame.isFd() || frame.id != id ||
      frame.len != kPackedFrameLength) {
    return std::nullopt;
  }
  PackedValues v{};
  for (std::size_t j = 0; j < kJointsPerPackedFrame; ++j) {
    v[j] = static_cast<std::int16_t>(cia301::getU16(&frame.data[2 * j]));
  }
  return v;
}

std::optional<std::size_t> packedFrameIndex(const CanFrame& frame, std::uint32_t base,
                                            std::size_t frames) noexcept {
  if (frame.isError() || frame.isExtended() || frame.isRemote() || frame.isFd() ||
      frame.id < base || frame.id - base >= frames || frame.len != kPackedFrameLength) {
    return std::nullopt;
  }
  return static_cast<std::size_t>(frame.id - base);
}

std::int16_t toPackedLsb(double value, double scale) noexcept {
  if (!std::isfinite(value) || !(scale > 0.0)) {
    return 0;
  }
  const double lsb = std::round(value / scale);
  if (lsb >= 32767.0) {
    return INT16_MAX;
  }
  if (lsb <= -32768.0) {
    return INT16_MIN;
  }
  return static_cast<std::int16_t>(lsb);
}

}  // namespace skillsynth::can
