#include "skillsynth/can/bus_error.hpp"

#include <linux/can/error.h>

namespace skillsynth::can {
namespace {
CanFrame errorFrame(std::uint32_t error_class) noexcept {
  // CAN_ERR_DLC: the kernel always sends error frames with 8 data bytes.
  CanFrame f = makeFrame(error_class, CAN_ERR_DLC);
  f.flags = kFlagError;
  return f;
}
}  // namespace

BusErrorEvent decodeBusError(const CanFrame& frame) noexcept {
  BusErrorEvent e;
  if (!frame.isError()) {
    return e;
  }
  const std::uint32_t cls = frame.id;
  e.bus_off = (cls & CAN_ERR_BUSOFF) != 0U;
  e.no_ack = (cls & CAN_ERR_ACK) != 0U;
  e.protocol = (cls & CAN_ERR_PROT) != 0U;
  e.restarted = (cls & CAN_ERR_RESTARTED) != 0U;
  if ((cls & CAN_ERR_CRTL) != 0U && frame.len > 1) {
    const std::uint8_t status = frame.data[1];
    e.error_passive = (status & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0U;
    e.error_warning = (status & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0U;
    e.controller = !e.error_passive && !e.error_warning && status != CAN_ERR_CRTL_ACTIVE;
  }
  return e;
}

CanFrame makeBusOffErrorFrame() noexcept {
  return errorFrame(CAN_ERR_BUSOFF);
}

CanFrame makeErrorPassiveFrame() noexcept {
  CanFrame f = errorFrame(CAN_ERR_CRTL);
  f.data[1] = CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE;
  return f;
}

CanFrame makeNoAckErrorFrame() noexcept {
  return errorFrame(CAN_ERR_ACK);
}

CanFrame makeRestartedErrorFrame() noexcept {
  return errorFrame(CAN_ERR_RESTARTED);
}

std::uint32_t subscribedErrorClasses() noexcept {
  return CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_ACK | CAN_ERR_PROT | CAN_ERR_TRX |
         CAN_ERR_RESTARTED | CAN_ERR_TX_TIMEOUT;
}

}  // namespace skillsynth::can
