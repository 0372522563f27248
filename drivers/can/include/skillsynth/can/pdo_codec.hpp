#pragma once
// The cyclic PDOs of a CiA 402 joint drive, with the fixed mapping the driver
// writes at start-up (pdo_mapping.hpp) and the emulator accepts:
//
//   RPDO1 (0x200 + node), controller -> drive, taken on the next SYNC:
//     CST (mode 10): controlword 6040h u16 | target torque 6071h i16     4 bytes
//     CSP (mode 8):  controlword 6040h u16 | target position 607Ah i32   6 bytes
//   TPDO1 (0x180 + node), drive -> controller, sent on every SYNC:
//     statusword 6041h u16 | position actual 6064h i32 | current actual 6078h i16   8 bytes
//
// All fields little-endian (CiA 301 7.1.2). Decoders check id and exact length.

#include <cstdint>
#include <optional>

#include "skillsynth/can/can_frame.hpp"

namespace skillsynth::can {

enum class DriveMode : std::uint8_t {
  kCyclicSyncTorque,    ///< 6060h = 10
  kCyclicSyncPosition,  ///< 6060h = 8
};

struct RxPdo1 {
  std::uint16_t controlword = 0;
  std::int32_t target =
      0;  ///< per mille of rated torque (CST, int16 range) or position counts (CSP)
};

struct TxPdo1 {
  std::uint16_t statusword = 0;
  std::int32_t position_counts = 0;    ///< 6064h
  std::int16_t current_per_mille = 0;  ///< 6078h, per mille of rated current
};

[[nodiscard]] std::uint8_t rxPdo1Length(DriveMode mode) noexcept;
inline constexpr std::uint8_t kTxPdo1Length = 8;

/// CST targets outside int16 are saturated (a torque command never wraps).
[[nodiscard]] CanFrame encodeRxPdo1(std::uint8_t node, DriveMode mode, const RxPdo1& pdo) noexcept;
[[nodiscard]] std::optional<RxPdo1> decodeRxPdo1(const CanFrame& frame, std::uint8_t node,
                                                 DriveMode mode) noexcept;

[[nodiscard]] CanFrame encodeTxPdo1(std::uint8_t node, const TxPdo1& pdo) noexcept;
/// Node id from a TPDO1 identifier (0x181..0x1FF) with the right length.
[[nodiscard]] std::optional<std::uint8_t> txPdo1Node(const CanFrame& frame) noexcept;
[[nodiscard]] std::optional<TxPdo1> decodeTxPdo1(const CanFrame& frame) noexcept;

}  // namespace skillsynth::can
