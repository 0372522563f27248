#include "skillsynth/can/cia402.hpp"

namespace skillsynth::can::cia402 {

std::string_view toString(DriveState state) noexcept {
  switch (state) {
    case DriveState::kNotReadyToSwitchOn:
      return "NOT READY TO SWITCH ON";
    case DriveState::kSwitchOnDisabled:
      return "SWITCH ON DISABLED";
    case DriveState::kReadyToSwitchOn:
      return "READY TO SWITCH ON";
    case DriveState::kSwitchedOn:
      return "SWITCHED ON";
    case DriveState::kOperationEnabled:
      return "OPERATION ENABLED";
    case DriveState::kQuickStopActive:
      return "QUICK STOP ACTIVE";
    case DriveState::kFaultReactionActive:
      return "FAULT REACTION ACTIVE";
    case DriveState::kFault:
      return "FAULT";
    case DriveState::kUnknown:
      return "UNKNOWN";
  }
  return "UNKNOWN";
}

DriveState stateFromStatusword(std::uint16_t sw) noexcept {
  // Table 5: xxxx xxxx x0xx 0000 not ready; x1xx 0000 switch on disabled;
  // x01x 0001 ready; x01x 0011 switched on; x01x 0111 enabled;
  // x00x 0111 quick stop; x0xx 1111 fault reaction; x0xx 1000 fault.
  switch (sw & 0x004FU) {
    case 0x0000:
      return DriveState::kNotReadyToSwitchOn;
    case 0x0040:
      return DriveState::kSwitchOnDisabled;
    case 0x000F:
      return DriveState::kFaultReactionActive;
    case 0x0008:
      return DriveState::kFault;
    default:
      break;
  }
  switch (sw & 0x006FU) {
    case 0x0021:
      return DriveState::kReadyToSwitchOn;
    case 0x0023:
      return DriveState::kSwitchedOn;
    case 0x0027:
      return DriveState::kOperationEnabled;
    case 0x0007:
      return DriveState::kQuickStopActive;
    default:
      return DriveState::kUnknown;
  }
}

std::uint16_t statuswordFor(DriveState state) noexcept {
  constexpr std::uint16_t kVoltageEnabled = 0x0010;  // bit 4
  constexpr std::uint16_t kRemote = 0x0200;          // bit 9
  switch (state) {
    case DriveState::kNotReadyToSwitchOn:
      return 0x0000;
    case DriveState::kSwitchOnDisabled:
      return 0x0040 | kRemote;
    case DriveState::kReadyToSwitchOn:
      return 0x0021 | kVoltageEnabled | kRemote;
    case DriveState::kSwitchedOn:
      return 0x0023 | kVoltageEnabled | kRemote;
    case DriveState::kOperationEnabled:
      return 0x0027 | kVoltageEnabled | kRemote;
    case DriveState::kQuickStopActive:
      return 0x0007 | kVoltageEnabled | kRemote;
    case DriveState::kFaultReactionActive:
      return 0x000F | kVoltageEnabled | kRemote;
    case DriveState::kFault:
      return 0x0008 | kRemote;
    case DriveState::kUnknown:
      return 0xFFFF;
  }
  return 0xFFFF;
}

std::uint16_t nextControlword(DriveState state, bool enable, bool fault_reset_high) noexcept {
  if (!enable) {
    return state == DriveState::kFault && !fault_reset_high ? kCwFaultReset : kCwDisableVoltage;
  }
  switch (state) {
    case DriveState::kSwitchOnDisabled:
      return kCwShutdown;  // transition 2
    case DriveState::kReadyToSwitchOn:
      return kCwSwitchOn;  // 3
    case DriveState::kSwitchedOn:
    case DriveState::kOperationEnabled:
      return kCwEnableOperation;  // 4, then hold
    case DriveState::kFault:
      return fault_reset_high ? kCwDisableVoltage : kCwFaultReset;  // 15 on the rising edge
    case DriveState::kQuickStopActive:     // 12: back to SWITCH ON DISABLED, then up again
    case DriveState::kNotReadyToSwitchOn:  // these the drive leaves by itself: wait
    case DriveState::kFaultReactionActive:
    case DriveState::kUnknown:
      return kCwDisableVoltage;
  }
  return kCwDisableVoltage;
}

void DriveStateMachine::initialised() noexcept {
  if (state_ == DriveState::kNotReadyToSwitchOn) {
    state_ = DriveState::kSwitchOnDisabled;
  }
}

void DriveStateMachine::applyControlword(std::uint16_t cw) noexcept {
  const bool fault_reset = (cw & kCwFaultReset) != 0;
  const bool rising = fault_reset && !last_fault_reset_;
  last_fault_reset_ = fault_reset;
  // Table 4 coding, bit 7 = 0 (except fault reset): x = don't care.
  const bool disable_voltage = (cw & 0x0002U) == 0;         // xxx xx0x
  const bool quick_stop = (cw & 0x0006U) == 0x0002U;        // xxx x01x
  const bool shutdown = (cw & 0x0087U) == 0x0006U;          // 0xxx x110
  const bool switch_on = (cw & 0x008FU) == 0x0007U;         // 0xxx 0111
  const bool enable_operation = (cw & 0x008FU) == 0x000FU;  // 0xxx 1111
  switch (state_) {
    case DriveState::kNotReadyToSwitchOn:
    case DriveState::kFaultReactionActive:
      return;
    case DriveState::kFault:
      if (rising) {
        state_ = DriveState::kSwitchOnDisabled;  // 15
      }
      return;
    case DriveState::kSwitchOnDisabled:
      if (shutdown) {
        state_ = DriveState::kReadyToSwitchOn;  // 2
      }
      return;
    case DriveState::kReadyToSwitchOn:
      if (disable_voltage || quick_stop) {
        state_ = DriveState::kSwitchOnDisabled;  // 7
      } else if (switch_on) {
        state_ = DriveState::kSwitchedOn;  // 3
      } else if (enable_operation) {
        state_ = DriveState::kOperationEnabled;  // 3 + 4 (allowed by 402-2 6.2.2)
      }
      return;
    case DriveState::kSwitchedOn:
      if (disable_voltage || quick_stop) {
        state_ = DriveState::kSwitchOnDisabled;  // 10
      } else if (shutdown) {
        state_ = DriveState::kReadyToSwitchOn;  // 6
      } else if (enable_operation) {
        state_ = DriveState::kOperationEnabled;  // 4
      }
      return;
    case DriveState::kOperationEnabled:
      if (disable_voltage) {
        state_ = DriveState::kSwitchOnDisabled;  // 9
      } else if (quick_stop) {
        state_ = DriveState::kQuickStopActive;  // 11
      } else if (shutdown) {
        state_ = DriveState::kReadyToSwitchOn;  // 8
      } else if (switch_on) {
        state_ = DriveState::kSwitchedOn;  // 5
      }
      return;
    case DriveState::kQuickStopActive:
      if (disable_voltage) {
        state_ = DriveState::kSwitchOnDisabled;  // 12
      } else if (enable_operation) {
        state_ = DriveState::kOperationEnabled;  // 16
      }
      return;
    case DriveState::kUnknown:
      return;
  }
}

void DriveStateMachine::fault() noexcept {
  if (state_ != DriveState::kFault) {
    state_ = DriveState::kFaultReactionActive;  // 13
  }
}

void DriveStateMachine::settle() noexcept {
  if (state_ == DriveState::kFaultReactionActive) {
    state_ = DriveState::kFault;  // 14
  } else if (state_ == DriveState::kQuickStopActive) {
    state_ = DriveState::kSwitchOnDisabled;  // 12, quick stop option 2: done
  }
}

void DriveStateMachine::reset() noexcept {
  state_ = DriveState::kNotReadyToSwitchOn;
  last_fault_reset_ = false;
}

}  // namespace skillsynth::can::cia402
