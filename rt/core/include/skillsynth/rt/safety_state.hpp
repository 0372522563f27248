#pragma once
// Supervisor states and fault codes. The numeric values are part of the wire
// format (proto/ControllerStatus): append, never renumber.

#include <cstdint>
#include <string_view>

namespace skillsynth::rt {

enum class SafetyState : std::uint8_t {
  kInit = 0,      ///< start-up; outputs zero
  kDisabled = 1,  ///< running, outputs zero, waiting for enable
  kEnabled = 2,   ///< tracking the setpoint stream (or holding until it starts)
  kHold = 3,      ///< stale stream or operator hold: hold measured position, damped
  kFault = 4,     ///< outputs zero, latched until reset
  kEstop = 5,     ///< outputs zero, latched until reset
  kHoming = 6,    ///< referencing joints (from DISABLED): homing moves only, no setpoints
};

enum class FaultCode : std::uint8_t {
  kNone = 0,
  kPositionLimit = 1,
  kVelocityLimit = 2,
  kCurrentLimit = 3,
  kEncoderJump = 4,
  kEncoderStuck = 5,
  kAdcSaturation = 6,
  kOverruns = 7,      ///< consecutive overruns past the configured limit
  kHalError = 8,      ///< the HAL reported an I/O error
  kEstopCommand = 9,  ///< estop from the operator
  kStall = 10,        ///< one cycle started later than safety.stall_fault_s after its deadline
  kLostFrames = 11,   ///< an actuator delivered no data for more than lost_frame_tolerance cycles
  kI2t = 12,          ///< an actuator's I2t (thermal) budget is spent
  kPositionUnknown = 13,          ///< an outage longer than the encoder unwrap can bridge
  kClockError = 14,               ///< the sleep to a deadline failed (not an interruption)
  kHomingNoStop = 15,             ///< homing: no stop within the configured travel
  kHomingJammed = 16,             ///< homing: a stop (current up, velocity down) far too early
  kHomingOffsetImplausible = 17,  ///< homing an absolute joint: its angle is outside the window
};

[[nodiscard]] constexpr std::string_view toString(SafetyState s) noexcept {
  switch (s) {
    case SafetyState::kInit:
      return "INIT";
    case SafetyState::kDisabled:
      return "DISABLED";
    case SafetyState::kEnabled:
      return "ENABLED";
    case SafetyState::kHold:
      return "HOLD";
    case SafetyState::kFault:
      return "FAULT";
    case SafetyState::kEstop:
      return "ESTOP";
    case SafetyState::kHoming:
      return "HOMING";
  }
  return "UNKNOWN";
}

[[nodiscard]] constexpr std::string_view toString(FaultCode f) noexcept {
  switch (f) {
    case FaultCode::kNone:
      return "none";
    case FaultCode::kPositionLimit:
      return "position_limit";
    case FaultCode::kVelocityLimit:
      return "velocity_limit";
    case FaultCode::kCurrentLimit:
      return "current_limit";
    case FaultCode::kEncoderJump:
      return "encoder_jump";
    case FaultCode::kEncoderStuck:
      return "encoder_stuck";
    case FaultCode::kAdcSaturation:
      return "adc_saturation";
    case FaultCode::kOverruns:
      return "overruns";
    case FaultCode::kHalError:
      return "hal_error";
    case FaultCode::kEstopCommand:
      return "estop_command";
    case FaultCode::kStall:
      return "stall";
    case FaultCode::kLostFrames:
      return "lost_frames";
    case FaultCode::kI2t:
      return "i2t";
    case FaultCode::kPositionUnknown:
      return "position_unknown";
    case FaultCode::kClockError:
      return "clock_error";
    case FaultCode::kHomingNoStop:
      return "homing_no_stop";
    case FaultCode::kHomingJammed:
      return "homing_jammed";
    case FaultCode::kHomingOffsetImplausible:
      return "homing_offset_implausible";
  }
  return "unknown";
}

}  // namespace skillsynth::rt
