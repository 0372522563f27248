#pragma once
// Turns fuzzer bytes into a CanFrame the way a bus could deliver it: flags,
// an identifier, a length that may lie about the payload, and the payload.
// Input layout: flags, id low byte, id high byte (11 bits kept), len (0..64),
// payload. The decoders must never read past `len`, never accept a frame of
// the wrong length, and never crash (SKILLSYNTH_FUZZ_CHECK in each target).

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "skillsynth/can/can_frame.hpp"

namespace skillsynth::can::fuzz {

inline CanFrame frameFrom(const std::uint8_t* data, std::size_t size) {
  CanFrame f;
  if (size < 4) {
    return f;
  }
  f.flags = data[0];
  f.id = static_cast<std::uint32_t>(data[1] | (data[2] << 8)) & 0x7FFU;
  f.len = static_cast<std::uint8_t>(data[3] % (kFdMaxLen + 1));
  const std::size_t n = size - 4 < f.len ? size - 4 : f.len;
  std::memcpy(f.data.data(), data + 4, n);
  // Bytes past what the fuzzer gave stay poisoned with a marker, not zero, so
  // a decoder that reads them produces values the checks below notice.
  for (std::size_t i = n; i < kFdMaxLen; ++i) {
    f.data[i] = 0xA5;
  }
  return f;
}

}  // namespace skillsynth::can::fuzz
