#include "skillsynth/can/pdo_codec.hpp"

#include <algorithm>

#include "skillsynth/can/cia301.hpp"

namespace skillsynth::can {

using cia301::getU16;
using cia301::getU32;
using cia301::putU16;
using cia301::putU32;

std::uint8_t rxPdo1Length(DriveMode mode) noexcept {
  return mode == DriveMode::kCyclicSyncTorque ? 4 : 6;
}

CanFrame encodeRxPdo1(std::uint8_t node, DriveMode mode, const RxPdo1& pdo) noexcept {
  CanFrame f = makeFrame(cia301::kRpdo1Base + node, rxPdo1Length(mode));
  putU16(&f.data[0], pdo.controlword);
  if (mode == DriveMode::kCyclicSyncTorque) {
    const std::int32_t t = std::clamp<std::int32_t>(pdo.target, INT16_MIN, INT16_MAX);
    putU16(&f.data[2], static_cast<std::uint16_t>(static_cast<std::int16_t>(t)));
  } else {
    putU32(&f.data[2], static_cast<std::uint32_t>(pdo.target));
  }
  return f;
}

std::optional<RxPdo1> decodeRxPdo1(const CanFrame& frame, std::uint8_t node,
                                   DriveMode mode) noexcept {
  if (frame.isError() || frame.isExtended() || frame.isRemote() || frame.isFd() ||
      frame.id != cia301::kRpdo1Base + node || frame.len != rxPdo1Length(mode)) {
    return std::nullopt;
  }
  RxPdo1 pdo;
  pdo.controlword = getU16(&frame.data[0]);
  pdo.target = mode == DriveMode::kCyclicSyncTorque
                   ? static_cast<std::int16_t>(getU16(&frame.data[2]))
                   : static_cast<std::int32_t>(getU32(&frame.data[2]));
  return pdo;
}

CanFrame encodeTxPdo1(std::uint8_t node, const TxPdo1& pdo) noexcept {
  CanFrame f = makeFrame(cia301::kTpdo1Base + node, kTxPdo1Length);
  putU16(&f.data[0], pdo.statusword);
  putU32(&f.data[2], static_cast<std::uint32_t>(pdo.position_counts));
  putU16(&f.data[6], static_cast<std::uint16_t>(pdo.current_per_mille));
  return f;
}

std::optional<std::uint8_t> txPdo1Node(const CanFrame& frame) noexcept {
  if (frame.isError() || frame.isExtended() || frame.isRemote() || frame.isFd() ||
      frame.id <= cia301::kTpdo1Base || frame.id > cia301::kTpdo1Base + cia301::kMaxNodeId ||
      frame.len != kTxPdo1Length) {
    return std::nullopt;
  }
  return static_cast<std::uint8_t>(frame.id - cia301::kTpdo1Base);
}

std::optional<TxPdo1> decodeTxPdo1(const CanFrame& frame) noexcept {
  if (!txPdo1Node(frame)) {
    return std::nullopt;
  }
  TxPdo1 pdo;
  pdo.statusword = getU16(&frame.data[0]);
  pdo.position_counts = static_cast<std::int32_t>(getU32(&frame.data[2]));
  pdo.current_per_mille = static_cast<std::int16_t>(getU16(&frame.data[6]));
  return pdo;
}

}  // namespace skillsynth::can
