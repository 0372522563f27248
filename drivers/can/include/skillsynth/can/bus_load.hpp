#pragma once
// Worst-case bus load: the bits a frame can take on the wire, with the
// largest number of stuff bits its content can force, over the bits the bus
// carries in one control period.
//
// Classic CAN (Davis, Burns, Bril, Lukkien, "Controller Area Network (CAN)
// schedulability analysis: Refuted, revisited and revised", Real-Time Systems
// 35, 2007, eq. 1): a data frame with n bytes takes at most
//   standard id: 8n + 47 + floor((34 + 8n - 1) / 4) bits
//   extended id: 8n + 67 + floor((54 + 8n - 1) / 4) bits
// (47/67 fixed bits including the 3-bit interframe space; of them 34/54 plus
// the data are exposed to stuffing, one stuff bit per 4 after the first 5).
// CAN FD (ISO 11898-1:2015): arbitration phase at the nominal rate, data
// phase (DLC, data, stuff count, CRC with fixed stuff bits) at the data rate.

#include <cstdint>
#include <string>
#include <vector>

namespace skillsynth::can {

/// Worst-case bits of a classic data frame of `len` bytes (0..8).
[[nodiscard]] std::uint32_t classicFrameBits(std::uint8_t len, bool extended = false) noexcept;

/// CAN FD frame of `len` (0..64) bytes: bits at the nominal rate and at the
/// data rate (all at the nominal rate when the bit-rate switch is off).
struct FdFrameBits {
  std::uint32_t nominal_bits = 0;
  std::uint32_t data_bits = 0;
};
[[nodiscard]] FdFrameBits fdFrameBits(std::uint8_t len, bool extended, bool brs) noexcept;

/// Frames of one kind on one bus: `count` frames of `len` bytes every
/// `every_cycles` control periods (1 = every cycle; 25 = a 50 ms heartbeat at 500 Hz).
struct FrameLoadEntry {
  std::string what;  ///< e.g. "TPDO1 (statusword, position, current)"
  std::uint8_t len = 0;
  std::uint32_t count = 1;
  double every_cycles = 1.0;
  bool extended = false;
  bool fd = false;
  bool brs = false;
};

struct BusTiming {
  double bitrate_bit_s = 1'000'000.0;
  double data_bitrate_bit_s = 0.0;  ///< CAN FD data phase; 0 = no FD
  double period_s = 0.002;
};

struct BusLoad {
  double bits_per_cycle = 0.0;    ///< worst case, nominal-rate equivalent
  double time_per_cycle_s = 0.0;  ///< wire time of those bits
  double load = 0.0;              ///< time_per_cycle_s / period_s
};

/// Worst-case load of `entries` on a bus with `timing`.
[[nodiscard]] BusLoad computeBusLoad(const std::vector<FrameLoadEntry>& entries,
                                     const BusTiming& timing) noexcept;

}  // namespace skillsynth::can
