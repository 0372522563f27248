#include "skillsynth/can/sim/emulator_object_dictionary.hpp"

#include "skillsynth/can/cia402.hpp"

namespace skillsynth::can::sim {
namespace {

constexpr std::uint32_t mapEntry(std::uint16_t index, std::uint8_t bits) {
  return (static_cast<std::uint32_t>(index) << 16) | bits;
}

// The mapping the emulator implements (pdo_codec.hpp).
constexpr std::uint32_t kRpdoMap[] = {mapEntry(cia402::kControlword, 16),
                                      mapEntry(cia402::kTargetTorque, 16)};
constexpr std::uint32_t kTpdoMap[] = {mapEntry(cia402::kStatusword, 16),
                                      mapEntry(cia402::kPositionActual, 32),
                                      mapEntry(cia402::kCurrentActual, 16)};

}  // namespace

void EmulatorObjects::reset(std::uint8_t node) noexcept {
  *this = EmulatorObjects{};
  rpdo1_cob = cia301::kRpdo1Base + node;
  tpdo1_cob = cia301::kTpdo1Base + node;
}

std::optional<std::uint32_t> EmulatorObjects::write(cia301::SdoAddress at, std::uint32_t value,
                                                    std::uint8_t size) noexcept {
  using namespace cia301;
  const auto need = [&](std::uint8_t bytes) -> std::optional<std::uint32_t> {
    return size == bytes ? std::nullopt : std::optional<std::uint32_t>(kAbortLengthMismatch);
  };
  switch (at.index) {
    case cia402::kModesOfOperation:
      if (at.sub != 0) {
        return kAbortNoSubIndex;
      }
      if (auto a = need(1)) {
        return a;
      }
      // CST (the plant is torque driven) and homing (methods 35/37 only).
      if (static_cast<std::int8_t>(value) != cia402::kModeCyclicSyncTorque &&
          static_cast<std::int8_t>(value) != cia402::kModeHoming) {
        return kAbortValueRange;
      }
      mode = static_cast<std::int8_t>(value);
      return std::nullopt;
    case cia402::kHomingMethod:
      if (at.sub != 0) {
        return kAbortNoSubIndex;
      }
      if (auto a = need(1)) {
        return a;
      }
      homing_method = static_cast<std::int8_t>(value);
      return std::nullopt;
    case cia402::kHomeOffset:
      if (at.sub != 0) {
        return kAbortNoSubIndex;
      }
      if (auto a = need(4)) {
        return a;
      }
      home_offset = static_cast<std::int32_t>(value);
      return std::nullopt;
    case cia402::kQuickStopOption:
    case cia402::kAbortConnectionOption:
      if (at.sub != 0) {
        return kAbortNoSubIndex;
      }
      if (auto a = need(2)) {
        return a;
      }
      (at.index == cia402::kQuickStopOption ? quick_stop_option : abort_connection_option) =
          static_cast<std::int16_t>(value);
      return std::nullopt;
    case 0x1400:
    case 0x1800: {
      const bool rx = at.index == 0x1400;
      if (at.sub == 1) {
        if (auto a = need(4)) {
          return a;
        }
        (rx ? rpdo1_cob : tpdo1_cob) = value;
        return std::nullopt;
      }
      if (at.sub == 2) {
        if (auto a = need(1)) {
          return a;
        }
        // Synchronous every SYNC only (transmission type 1).
        if (value != 1) {
          return kAbortValueRange;
        }
        (rx ? rpdo1_type : tpdo1_type) = static_cast<std::uint8_t>(value);
        return std::nullopt;
      }
      return kAbortNoSubIndex;
    }
    case 0x1600:
    case 0x1A00: {
      const bool rx = at.index == 0x1600;
      const std::uint32_t* map = rx ? kRpdoMap : kTpdoMap;
      const std::uint8_t entries = rx ? 2 : 3;
      if ((rx ? rpdo1_cob : tpdo1_cob) < 0x80000000U) {
        return kAbortValueRange;  // CiA 301: mapping only while the PDO is invalid
      }
      if (at.sub == 0) {
        if (value != 0 && value != entries) {
          return kAbortNotMappable;
        }
        (rx ? rpdo1_count : tpdo1_count) = static_cast<std::uint8_t>(value);
        return std::nullopt;
      }
      if (at.sub > entries) {
        return kAbortNoSubIndex;
      }
      if (auto a = need(4)) {
        return a;
      }
      return value == map[at.sub - 1] ? std::nullopt
                                      : std::optional<std::uint32_t>(kAbortNotMappable);
    }
    case 0x1017:
      if (auto a = need(2)) {
        return a;
      }
      producer_heartbeat_ms = static_cast<std::uint16_t>(value);
      return std::nullopt;
    case 0x1016:
      if (at.sub != 1) {
        return kAbortNoSubIndex;
      }
      if (auto a = need(4)) {
        return a;
      }
      consumer_heartbeat = value;
      return std::nullopt;
    default:
      return kAbortNoObject;
  }
}

}  // namespace skillsynth::can::sim
