#include "skillsynth/can/cia301.hpp"

namespace skillsynth::can::cia301 {
namespace {

bool plainStandard(const CanFrame& f) noexcept {
  return !f.isError() && !f.isExtended() && !f.isRemote() && !f.isFd();
}

std::optional<std::uint8_t> nodeOf(const CanFrame& f, std::uint32_t base) noexcept {
  if (!plainStandard(f) || f.id <= base || f.id > base + kMaxNodeId) {
    return std::nullopt;
  }
  return static_cast<std::uint8_t>(f.id - base);
}

CanFrame sdoFrame(std::uint32_t base, std::uint8_t node, std::uint8_t command,
                  SdoAddress at) noexcept {
  CanFrame f = makeFrame(base + node, 8);
  f.data[0] = command;
  putU16(&f.data[1], at.index);
  f.data[3] = at.sub;
  return f;
}

std::uint8_t expeditedSize(std::uint8_t command) noexcept {
  // n (bits 2-3) = bytes that do NOT contain data, valid when s is set.
  return (command & kSdoSizeIndicated) != 0 ? static_cast<std::uint8_t>(4 - ((command >> 2) & 3))
                                            : 4;
}

std::uint32_t maskToSize(std::uint32_t value, std::uint8_t size) noexcept {
  return size >= 4 ? value : value & ((1U << (8U * size)) - 1U);
}

/// An expedited transfer of `size` bytes (1 to 4; anything else sends 4):
/// CiA 301, SDO download/upload initiate protocols: the n bits of the command count the unused data
/// bytes.
CanFrame expeditedFrame(std::uint32_t base, std::uint8_t node, std::uint8_t command_specifier,
                        SdoAddress at, std::uint32_t value, std::uint8_t size) noexcept {
  const std::uint8_t n = size >= 1 && size <= 4 ? size : 4;
  const auto command = static_cast<std::uint8_t>(command_specifier | ((4 - n) << 2) |
                                                 kSdoExpedited | kSdoSizeIndicated);
  CanFrame f = sdoFrame(base, node, command, at);
  putU32(&f.data[4], maskToSize(value, n));
  return f;
}

/// The node and object address of an 8-byte SDO frame on `base`, the kind
/// and value left for the caller to decode from the command byte.
std::optional<SdoMessage> sdoHeader(const CanFrame& frame, std::uint32_t base) noexcept {
  const std::optional<std::uint8_t> node = nodeOf(frame, base);
  if (!node || frame.len != 8) {
    return std::nullopt;
  }
  SdoMessage m;
  m.node = *node;
  m.at = SdoAddress{getU16(&frame.data[1]), frame.data[3]};
  return m;
}

void takeExpeditedValue(SdoMessage& m, const CanFrame& frame) noexcept {
  m.size = expeditedSize(frame.data[0]);
  m.value = maskToSize(getU32(&frame.data[4]), m.size);
}

}  // namespace

CanFrame makeNmt(NmtCommand command, std::uint8_t node) noexcept {
  CanFrame f = makeFrame(kNmtCobId, 2);
  f.data[0] = static_cast<std::uint8_t>(command);
  f.data[1] = node;
  return f;
}

std::optional<NmtMessage> decodeNmt(const CanFrame& frame) noexcept {
  if (!plainStandard(frame) || frame.id != kNmtCobId || frame.len != 2 ||
      frame.data[1] > kMaxNodeId) {
    return std::nullopt;
  }
  switch (frame.data[0]) {
    case 0x01:
    case 0x02:
    case 0x80:
    case 0x81:
    case 0x82:
      return NmtMessage{static_cast<NmtCommand>(frame.data[0]), frame.data[1]};
    default:
      return std::nullopt;
  }
}

CanFrame makeSync() noexcept {
  return makeFrame(kSyncCobId, 0);
}

bool isSync(const CanFrame& frame) noexcept {
  // CiA 301 7.2.5: 0 bytes, or 1 byte with the SYNC counter.
  return plainStandard(frame) && frame.id == kSyncCobId && frame.len <= 1;
}

CanFrame makeHeartbeat(std::uint8_t node, NmtState state) noexcept {
  CanFrame f = makeFrame(kHeartbeatBase + node, 1);
  f.data[0] = static_cast<std::uint8_t>(state);
  return f;
}

std::optional<Heartbeat> decodeHeartbeat(const CanFrame& frame) noexcept {
  const std::optional<std::uint8_t> node = nodeOf(frame, kHeartbeatBase);
  if (!node || frame.len != 1) {
    return std::nullopt;
  }
  // Bit 7 is the node-guarding toggle; heartbeat producers send it as 0.
  switch (frame.data[0]) {
    case 0x00:
    case 0x04:
    case 0x05:
    case 0x7F:
      return Heartbeat{*node, static_cast<NmtState>(frame.data[0])};
    default:
      return std::nullopt;
  }
}

CanFrame makeEmergency(const Emergency& emcy) noexcept {
  CanFrame f = makeFrame(kEmcyBase + emcy.node, 8);
  putU16(&f.data[0], emcy.error_code);
  f.data[2] = emcy.error_register;
  for (int i = 0; i < 5; ++i) {
    f.data[3 + i] = emcy.manufacturer[i];
  }
  return f;
}

std::optional<Emergency> decodeEmergency(const CanFrame& frame) noexcept {
  const std::optional<std::uint8_t> node = nodeOf(frame, kEmcyBase);
  if (!node || frame.len != 8) {
    return std::nullopt;
  }
  Emergency e;
  e.node = *node;
  e.error_code = getU16(&frame.data[0]);
  e.error_register = frame.data[2];
  for (int i = 0; i < 5; ++i) {
    e.manufacturer[i] = frame.data[3 + i];
  }
  return e;
}

CanFrame makeSdoDownload(std::uint8_t node, SdoAddress at, std::uint32_t value,
                         std::uint8_t size) noexcept {
  return expeditedFrame(kSdoRequestBase, node, kSdoCcsDownloadInitiate, at, value, size);
}

CanFrame makeSdoUpload(std::uint8_t node, SdoAddress at) noexcept {
  return sdoFrame(kSdoRequestBase, node, kSdoCcsUploadInitiate, at);
}

std::optional<SdoMessage> decodeSdoRequest(const CanFrame& frame) noexcept {
  std::optional<SdoMessage> header = sdoHeader(frame, kSdoRequestBase);
  if (!header) {
    return std::nullopt;
  }
  SdoMessage& m = *header;
  const std::uint8_t command = frame.data[0];
  const std::uint8_t cs = command & 0xE0U;
  if (cs == kSdoCcsDownloadInitiate) {
    if ((command & kSdoExpedited) == 0 || (command & 0x10U) != 0) {
      return std::nullopt;  // segmented transfers are not part of this profile
    }
    m.kind = SdoKind::kDownload;
    takeExpeditedValue(m, frame);
    return m;
  }
  if (cs == kSdoCcsUploadInitiate && (command & 0x1FU) == 0) {
    m.kind = SdoKind::kUpload;
    return m;
  }
  if (command == kSdoAbort) {
    m.kind = SdoKind::kAbort;
    m.value = getU32(&frame.data[4]);
    return m;
  }
  return std::nullopt;
}

std::optional<SdoMessage> decodeSdoResponse(const CanFrame& frame) noexcept {
  std::optional<SdoMessage> header = sdoHeader(frame, kSdoResponseBase);
  if (!header) {
    return std::nullopt;
  }
  SdoMessage& m = *header;
  const std::uint8_t command = frame.data[0];
  if (command == kSdoScsDownloadInitiate) {
    m.kind = SdoKind::kDownload;
    return m;
  }
  if ((command & 0xE0U) == kSdoScsUploadInitiate && (command & kSdoExpedited) != 0 &&
      (command & 0x10U) == 0) {
    m.kind = SdoKind::kUpload;
    takeExpeditedValue(m, frame);
    return m;
  }
  if (command == kSdoAbort) {
    m.kind = SdoKind::kAbort;
    m.value = getU32(&frame.data[4]);
    return m;
  }
  return std::nullopt;
}

CanFrame makeSdoDownloadAck(std::uint8_t node, SdoAddress at) noexcept {
  return sdoFrame(kSdoResponseBase, node, kSdoScsDownloadInitiate, at);
}

CanFrame makeSdoUploadReply(std::uint8_t node, SdoAddress at, std::uint32_t value,
                            std::uint8_t size) noexcept {
  return expeditedFrame(kSdoResponseBase, node, kSdoScsUploadInitiate, at, value, size);
}

CanFrame makeSdoAbort(std::uint32_t cob_base, std::uint8_t node, SdoAddress at,
                      std::uint32_t code) noexcept {
  CanFrame f = sdoFrame(cob_base, node, kSdoAbort, at);
  putU32(&f.data[4], code);
  return f;
}

}  // namespace skillsynth::can::cia301
