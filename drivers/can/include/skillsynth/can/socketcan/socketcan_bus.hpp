#pragma once
// A CanBus over one Linux SocketCAN raw socket (PF_CAN, SOCK_RAW, CAN_RAW):
// non-blocking, with the configured receive filters, the error-frame filter
// (bus-off, error-passive, ACK, controller and protocol problems),
// SO_RXQ_OVFL for frames the kernel dropped and SO_TIMESTAMP receive times,
// and CAN FD frames when asked for. The bit rate is the interface's
// (`ip link set can0 type can bitrate 1000000`), not this class's business.

#include <cstdint>
#include <string>

#include "skillsynth/can/can_bus.hpp"

namespace skillsynth::can {

/// Whether this kernel offers AF_CAN raw sockets; `reason` says why not
/// (errno text, the module to load). Non-RT.
[[nodiscard]] bool socketCanAvailable(std::string* reason = nullptr);

class SocketCanBus final : public CanBus {
 public:
  /// Opens and binds a raw socket on `interface`. Non-RT. Throws
  /// std::runtime_error naming the interface and the refused step (no AF_CAN
  /// in the kernel, no such interface, FD not supported, ...).
  SocketCanBus(const std::string& interface, const CanBusOptions& options);
  ~SocketCanBus() override;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  [[nodiscard]] CanIoStatus tryReceive(CanFrame& frame) noexcept override;
  [[nodiscard]] CanIoStatus trySend(const CanFrame& frame) noexcept override;
  [[nodiscard]] std::uint64_t droppedFrames() const noexcept override { return dropped_; }
  [[nodiscard]] bool waitReadable(std::int64_t timeout_ns) noexcept override;
  [[nodiscard]] const std::string& name() const noexcept override { return interface_; }

  [[nodiscard]] int fd() const noexcept { return fd_; }

 private:
  std::string interface_;
  bool fd_frames_ = false;
  int fd_ = -1;
  std::uint64_t dropped_ = 0;
  // recvmsg() control buffer, sized once for SO_TIMESTAMP + SO_RXQ_OVFL.
  alignas(8) unsigned char control_[128]{};
};

}  // namespace skillsynth::can
