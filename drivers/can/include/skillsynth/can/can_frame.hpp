#pragma once
// One CAN or CAN FD frame as every backend hands it over: the same layout for
// SocketCAN and the virtual bus, so codecs and tests never see the difference.

#include <array>
#include <cstdint>

namespace skillsynth::can {

/// Largest payload: 8 bytes classic CAN, 64 bytes CAN FD (ISO 11898-1:2015).
inline constexpr std::uint8_t kClassicMaxLen = 8;
inline constexpr std::uint8_t kFdMaxLen = 64;

/// Frame flags (bit set).
enum CanFrameFlag : std::uint8_t {
  kFlagExtended = 1U << 0,  ///< 29-bit identifier
  kFlagRemote = 1U << 1,    ///< remote transmission request (classic only)
  kFlagFd = 1U << 2,        ///< CAN FD frame
  kFlagBrs = 1U << 3,       ///< CAN FD bit-rate switch
  kFlagError = 1U << 4,     ///< error frame: `id` holds the CAN_ERR_* class bits
};

struct CanFrame {
  std::uint32_t id = 0;       ///< 11-bit, 29-bit (kFlagExtended) or error class (kFlagError)
  std::uint8_t len = 0;       ///< payload bytes
  std::uint8_t flags = 0;     ///< CanFrameFlag bits
  std::int64_t stamp_ns = 0;  ///< receive time (SO_TIMESTAMP, CLOCK_REALTIME); 0 = not known
  std::array<std::uint8_t, kFdMaxLen> data{};

  [[nodiscard]] bool isError() const noexcept { return (flags & kFlagError) != 0; }
  [[nodiscard]] bool isFd() const noexcept { return (flags & kFlagFd) != 0; }
  [[nodiscard]] bool isExtended() const noexcept { return (flags & kFlagExtended) != 0; }
  [[nodiscard]] bool isRemote() const noexcept { return (flags & kFlagRemote) != 0; }
};

/// A standard-identifier data frame of `len` bytes, zeroed.
[[nodiscard]] inline CanFrame makeFrame(std::uint32_t id, std::uint8_t len) noexcept {
  CanFrame f;
  f.id = id;
  f.len = len;
  return f;
}

}  // namespace skillsynth::can
