#include "skillsynth/can/bus_load.hpp"

#include <algorithm>

namespace skillsynth::can {
namespace {

// ISO 11898-1:2015 table: CAN FD data length codes above 8 round up to 12,
// 16, 20, 24, 32, 48, 64 bytes; the frame carries the rounded length.
std::uint32_t fdPayloadBytes(std::uint8_t len) noexcept {
  constexpr std::uint32_t kSizes[] = {8, 12, 16, 20, 24, 32, 48, 64};
  if (len <= 8) {
    return len;
  }
  for (const std::uint32_t s : kSizes) {
    if (len <= s) {
      return s;
    }
  }
  return 64;
}

}  // namespace

std::uint32_t classicFrameBits(std::uint8_t len, bool extended) noexcept {
  const std::uint32_t n = std::min<std::uint32_t>(len, 8);
  const std::uint32_t exposed = (extended ? 54U : 34U) + 8U * n;
  return 8U * n + (extended ? 67U : 47U) + (exposed - 1U) / 4U;
}

FdFrameBits fdFrameBits(std::uint8_t len, bool extended, bool brs) noexcept {
  const std::uint32_t n = fdPayloadBytes(len);
  // Arbitration phase: SOF, id (11 or 11+SRR+IDE+18), RRS, IDE, FDF, res, BRS.
  const std::uint32_t arbitration =
      extended ? 1U + 11U + 2U + 18U + 1U + 3U : 1U + 11U + 1U + 1U + 1U + 1U + 1U;
  const std::uint32_t arbitration_stuffed = arbitration + (arbitration - 1U) / 4U;
  // Data phase: ESI, DLC (4), data, then the stuff count (4) and CRC (17 or
  // 21) with fixed stuff bits, one every 4 bits plus one before (ISO 11898-1 10.4.2.6).
  const std::uint32_t dynamic = 1U + 4U + 8U * n;
  const std::uint32_t dynamic_stuffed = dynamic + dynamic / 4U;
  const std::uint32_t crc = n <= 16 ? 17U : 21U;
  const std::uint32_t crc_field = 4U + crc + (4U + crc) / 4U + 1U;
  const std::uint32_t data_phase = dynamic_stuffed + crc_field;
  // CRC delimiter, ACK slot + delimiter, EOF 7, IFS 3 at the nominal rate.
  const std::uint32_t tail = 1U + 2U + 7U + 3U;
  FdFrameBits bits;
  if (brs) {
    bits.nominal_bits = arbitration_stuffed + tail;
    bits.data_bits = data_phase;
  } else {
    bits.nominal_bits = arbitration_stuffed + data_phase + tail;
  }
  return bits;
}

BusLoad computeBusLoad(const std::vector<FrameLoadEntry>& entries,
                       const BusTiming& timing) noexcept {
  BusLoad load;
  const double data_rate =
      timing.data_bitrate_bit_s > 0.0 ? timing.data_bitrate_bit_s : timing.bitrate_bit_s;
  for (const FrameLoadEntry& e : entries) {
    const double per_cycle = static_cast<double>(e.count) / std::max(e.every_cycles, 1e-9);
    double seconds = 0.0;
    if (e.fd) {
      const FdFrameBits b = fdFrameBits(e.len, e.extended, e.brs);
      seconds = b.nominal_bits / timing.bitrate_bit_s + b.data_bits / data_rate;
    } else {
      seconds = classicFrameBits(e.len, e.extended) / timing.bitrate_bit_s;
    }
    load.time_per_cycle_s += per_cycle * seconds;
  }
  load.bits_per_cycle = load.time_per_cycle_s * timing.bitrate_bit_s;
  load.load = timing.period_s > 0.0 ? load.time_per_cycle_s / timing.period_s : 0.0;
  return load;
}

}  // namespace skillsynth::can
