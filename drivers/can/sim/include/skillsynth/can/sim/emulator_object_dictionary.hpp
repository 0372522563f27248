#pragma once
// The few objects an emulated CiA 402 drive answers over SDO: what the
// driver writes at start-up (mode, quick stop and abort-connection options,
// PDO communication and mapping, heartbeats) and a few it may read. A write
// of a mapping other than the one the emulator implements is refused with
// abort 06040041h (object cannot be mapped), as a real drive with a fixed
// mapping would.

#include <cstdint>
#include <optional>

#include "skillsynth/can/cia301.hpp"

namespace skillsynth::can::sim {

struct EmulatorObjects {
  std::int8_t mode = 0;                      ///< 6060h
  std::int16_t quick_stop_option = 2;        ///< 605Ah
  std::int16_t abort_connection_option = 1;  ///< 6007h: 1 = fault signal (CiA 402 default)
  std::uint32_t rpdo1_cob = 0;               ///< 1400h:01 (bit 31: invalid)
  std::uint32_t tpdo1_cob = 0;               ///< 1800h:01
  std::uint8_t rpdo1_type = 1;               ///< 1400h:02
  std::uint8_t tpdo1_type = 1;               ///< 1800h:02
  std::uint8_t rpdo1_count = 2;              ///< 1600h:00
  std::uint8_t tpdo1_count = 3;              ///< 1A00h:00
  std::uint16_t producer_heartbeat_ms = 0;   ///< 1017h
  std::uint32_t consumer_heartbeat = 0;      ///< 1016h:01 = node << 16 | ms
  std::int8_t homing_method = 0;             ///< 6098h
  std::int32_t home_offset = 0;              ///< 607Ch, counts

  /// Defaults after NMT reset for node `node`: the fixed PDO mapping enabled.
  void reset(std::uint8_t node) noexcept;
  [[nodiscard]] bool rpdoValid() const noexcept { return (rpdo1_cob & 0x80000000U) == 0; }
  [[nodiscard]] bool tpdoValid() const noexcept { return (tpdo1_cob & 0x80000000U) == 0; }
  [[nodiscard]] std::uint8_t consumerNode() const noexcept {
    return static_cast<std::uint8_t>((consumer_heartbeat >> 16) & 0x7FU);
  }
  [[nodiscard]] std::uint16_t consumerMs() const noexcept {
    return static_cast<std::uint16_t>(consumer_heartbeat & 0xFFFFU);
  }

  /// Applies an expedited download; the abort code, or nullopt when taken.
  [[nodiscard]] std::optional<std::uint32_t> write(cia301::SdoAddress at, std::uint32_t value,
                                                   std::uint8_t size) noexcept;
};

}  // namespace skillsynth::can::sim
