#pragma once
// The cyclic I/O side of one CAN bus: non-blocking receive and send of single
// frames. Backends: socketcan/ (Linux PF_CAN raw socket) and virtual/ (an
// in-process bus for machines without CAN in the kernel). Opening, filters,
// bit rate and bus-off recovery belong to each backend's set-up (non-RT).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "skillsynth/can/can_frame.hpp"

namespace skillsynth::can {

/// Result of one non-blocking call. Never an exception on the RT path.
enum class CanIoStatus : std::uint8_t {
  kOk = 0,
  kWouldBlock,  ///< receive: nothing queued; send: the transmit queue is full
  kBusOff,      ///< the controller is bus-off: nothing can be sent
  kDown,        ///< the interface is down or gone
  kBadFrame,    ///< the frame does not fit this bus (length, FD on a classic bus)
  kError,       ///< any other failure of the system call
};

[[nodiscard]] std::string_view toString(CanIoStatus status) noexcept;

/// Receive filter: a frame is accepted when (frame.id & mask) == (id & mask),
/// as SocketCAN's struct can_filter.
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
};

/// What a bus endpoint delivers and how.
struct CanBusOptions {
  /// Accepted identifiers; empty = every frame.
  std::vector<CanFilter> filters;
  /// Deliver error frames (bus-off, error-passive, ACK, controller problems).
  bool error_frames = true;
  /// Accept and send CAN FD frames (needs an FD-capable interface).
  bool fd = false;
  /// Receive queue capacity of the virtual backend (SocketCAN: the socket's
  /// receive buffer decides).
  std::size_t receive_capacity = 256;
};

/// One endpoint on one bus. `tryReceive`/`trySend` are non-blocking, noexcept
/// and allocation-free: callable from the RT thread. One thread per endpoint.
class CanBus {
 public:
  virtual ~CanBus() = default;

  /// Takes the oldest queued frame (data or error frame) into `frame`.
  [[nodiscard]] virtual CanIoStatus tryReceive(CanFrame& frame) noexcept = 0;
  /// Queues `frame` for transmission.
  [[nodiscard]] virtual CanIoStatus trySend(const CanFrame& frame) noexcept = 0;
  /// Frames lost because the receive queue was full, since opening
  /// (SocketCAN: SO_RXQ_OVFL).
  [[nodiscard]] virtual std::uint64_t droppedFrames() const noexcept = 0;
  /// Blocks up to `timeout_ns` until a frame can be received. Non-RT only
  /// (start-up handshakes, tools); true when one is ready.
  [[nodiscard]] virtual bool waitReadable(std::int64_t timeout_ns) noexcept = 0;
  /// Interface name, for messages.
  [[nodiscard]] virtual const std::string& name() const noexcept = 0;
};

/// True when `frame` passes `filters` (empty: everything). Error frames are
/// not filtered by id.
[[nodiscard]] bool passesFilters(const std::vector<CanFilter>& filters,
                                 const CanFrame& frame) noexcept;

}  // namespace skillsynth::can
