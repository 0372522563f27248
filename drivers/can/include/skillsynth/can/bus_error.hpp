#pragma once
// Decoding of error frames into the conditions the driver acts on. Both
// backends deliver Linux's error-frame encoding (linux/can/error.h: the class
// in the identifier, controller status in data[1]), so one decoder serves both.

#include <cstdint>

#include "skillsynth/can/can_frame.hpp"

namespace skillsynth::can {

struct BusErrorEvent {
  bool bus_off = false;        ///< CAN_ERR_BUSOFF
  bool error_passive = false;  ///< CAN_ERR_CRTL with RX/TX passive
  bool error_warning = false;  ///< CAN_ERR_CRTL with RX/TX warning
  bool no_ack = false;         ///< CAN_ERR_ACK: nobody acknowledged our frame
  bool controller = false;     ///< any other CAN_ERR_CRTL problem (queue overflow, ...)
  bool protocol = false;       ///< CAN_ERR_PROT: bit/stuff/form errors on the wire
  bool restarted = false;      ///< CAN_ERR_RESTARTED: the controller left bus-off
};

/// Decodes an error frame; a data frame decodes to no event.
[[nodiscard]] BusErrorEvent decodeBusError(const CanFrame& frame) noexcept;

/// Error frames a backend emits, in the kernel's encoding (virtual bus, tests).
[[nodiscard]] CanFrame makeBusOffErrorFrame() noexcept;
[[nodiscard]] CanFrame makeErrorPassiveFrame() noexcept;
[[nodiscard]] CanFrame makeNoAckErrorFrame() noexcept;
[[nodiscard]] CanFrame makeRestartedErrorFrame() noexcept;

/// The error classes the driver subscribes to (CAN_RAW_ERR_FILTER).
[[nodiscard]] std::uint32_t subscribedErrorClasses() noexcept;

}  // namespace skillsynth::can
