#pragma once
// CANopen application layer (CiA 301) frames the driver and the emulator
// exchange: NMT, SYNC, heartbeat, EMCY and expedited SDO. Encoders build the
// frame; decoders check identifier and exact length and return false on
// anything else, so a malformed frame is never taken for a valid one.
//
// Constants: CiA 301 v4.2.0, section 7.3.3 (pre-defined connection set:
// COB-IDs), 7.2.4 (SDO command specifiers), 7.2.7 (EMCY), 7.2.8.2 (NMT
// services, heartbeat states); cross-checked against lely-core
// (include/lely/co/nmt.h: CO_NMT_CS_*, CO_NMT_ST_*; include/lely/co/sdo.h).

#include <cstdint>
#include <optional>

#include "skillsynth/can/can_frame.hpp"

namespace skillsynth::can::cia301 {

// Pre-defined connection set (CiA 301 7.3.3, table 72).
inline constexpr std::uint32_t kNmtCobId = 0x000;
inline constexpr std::uint32_t kSyncCobId = 0x080;
inline constexpr std::uint32_t kEmcyBase = 0x080;         ///< + node id
inline constexpr std::uint32_t kTpdo1Base = 0x180;        ///< + node id
inline constexpr std::uint32_t kRpdo1Base = 0x200;        ///< + node id
inline constexpr std::uint32_t kSdoResponseBase = 0x580;  ///< server -> client, + node id
inline constexpr std::uint32_t kSdoRequestBase = 0x600;   ///< client -> server, + node id
inline constexpr std::uint32_t kHeartbeatBase = 0x700;    ///< + node id

inline constexpr std::uint8_t kMinNodeId = 1;
inline constexpr std::uint8_t kMaxNodeId = 127;

[[nodiscard]] constexpr bool validNodeId(unsigned node) noexcept {
  return node >= kMinNodeId && node <= kMaxNodeId;
}

/// NMT command specifiers (CiA 301 7.2.8.3.1; lely CO_NMT_CS_*).
enum class NmtCommand : std::uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};

/// NMT states in heartbeat messages (CiA 301 7.2.8.3.2.1; lely CO_NMT_ST_*).
enum class NmtState : std::uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};

/// NMT command to `node` (0 = every node).
[[nodiscard]] CanFrame makeNmt(NmtCommand command, std::uint8_t node) noexcept;
struct NmtMessage {
  NmtCommand command{};
  std::uint8_t node = 0;
};
[[nodiscard]] std::optional<NmtMessage> decodeNmt(const CanFrame& frame) noexcept;

/// SYNC without counter (0 bytes).
[[nodiscard]] CanFrame makeSync() noexcept;
[[nodiscard]] bool isSync(const CanFrame& frame) noexcept;

/// Heartbeat (or boot-up, state kBootUp) of `node`: 1 byte.
[[nodiscard]] CanFrame makeHeartbeat(std::uint8_t node, NmtState state) noexcept;
struct Heartbeat {
  std::uint8_t node = 0;
  NmtState state{};
};
[[nodiscard]] std::optional<Heartbeat> decodeHeartbeat(const CanFrame& frame) noexcept;

/// Emergency object (CiA 301 7.2.7.3.1): 8 bytes, error code 0 = error reset.
struct Emergency {
  std::uint8_t node = 0;
  std::uint16_t error_code = 0;     ///< CiA 301 table 21 / CiA 402 error codes
  std::uint8_t error_register = 0;  ///< object 0x1001
  std::uint8_t manufacturer[5]{};
};
[[nodiscard]] CanFrame makeEmergency(const Emergency& emcy) noexcept;
[[nodiscard]] std::optional<Emergency> decodeEmergency(const CanFrame& frame) noexcept;

// ---- Expedited SDO (CiA 301 7.2.4.3): 8 bytes, command byte, index LE, sub, 4 data bytes.
inline constexpr std::uint8_t kSdoCcsDownloadInitiate = 0x20;  ///< ccs 1 << 5
inline constexpr std::uint8_t kSdoCcsUploadInitiate = 0x40;    ///< ccs 2 << 5
inline constexpr std::uint8_t kSdoScsUploadInitiate = 0x40;    ///< scs 2 << 5
inline constexpr std::uint8_t kSdoScsDownloadInitiate = 0x60;  ///< scs 3 << 5
inline constexpr std::uint8_t kSdoAbort = 0x80;                ///< cs 4 << 5
inline constexpr std::uint8_t kSdoExpedited = 0x02;            ///< e bit
inline constexpr std::uint8_t kSdoSizeIndicated = 0x01;        ///< s bit

/// SDO abort codes used here (CiA 301 7.2.4.3.17, table 22).
inline constexpr std::uint32_t kAbortTimeout = 0x05040000;
inline constexpr std::uint32_t kAbortUnknownCommand = 0x05040001;
inline constexpr std::uint32_t kAbortReadOnly = 0x06010002;
inline constexpr std::uint32_t kAbortNoObject = 0x06020000;
inline constexpr std::uint32_t kAbortNotMappable = 0x06040041;
inline constexpr std::uint32_t kAbortLengthMismatch = 0x06070010;
inline constexpr std::uint32_t kAbortNoSubIndex = 0x06090011;
inline constexpr std::uint32_t kAbortValueRange = 0x06090030;

struct SdoAddress {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  friend bool operator==(const SdoAddress&, const SdoAddress&) = default;
};

/// Client request: expedited download of `size` (1..4) bytes, or upload.
[[nodiscard]] CanFrame makeSdoDownload(std::uint8_t node, SdoAddress at, std::uint32_t value,
                                       std::uint8_t size) noexcept;
[[nodiscard]] CanFrame makeSdoUpload(std::uint8_t node, SdoAddress at) noexcept;

enum class SdoKind : std::uint8_t { kDownload, kUpload, kAbort };

/// A decoded request (server side) or response (client side).
struct SdoMessage {
  std::uint8_t node = 0;
  SdoKind kind = SdoKind::kAbort;
  SdoAddress at;
  std::uint32_t value = 0;  ///< data (expedited), or the abort code
  std::uint8_t size = 0;    ///< data bytes, 0 when not indicated or not applicable
};
/// Server side: a request on 0x600 + node. Only expedited downloads, upload
/// initiates and aborts are accepted.
[[nodiscard]] std::optional<SdoMessage> decodeSdoRequest(const CanFrame& frame) noexcept;
/// Client side: a response on 0x580 + node (download ack, expedited upload, abort).
[[nodiscard]] std::optional<SdoMessage> decodeSdoResponse(const CanFrame& frame) noexcept;

/// Server answers.
[[nodiscard]] CanFrame makeSdoDownloadAck(std::uint8_t node, SdoAddress at) noexcept;
[[nodiscard]] CanFrame makeSdoUploadReply(std::uint8_t node, SdoAddress at, std::uint32_t value,
                                          std::uint8_t size) noexcept;
[[nodiscard]] CanFrame makeSdoAbort(std::uint32_t cob_base, std::uint8_t node, SdoAddress at,
                                    std::uint32_t code) noexcept;

// ---- Little-endian field access (CANopen is little-endian throughout).
[[nodiscard]] constexpr std::uint16_t getU16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
[[nodiscard]] constexpr std::uint32_t getU32(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
constexpr void putU16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v & 0xFFU);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
constexpr void putU32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) {
    p[i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFU);
  }
}

}  // namespace skillsynth::can::cia301
