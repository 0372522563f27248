#pragma once
// The supervisor's state machine (docs/architecture.md, States). It only decides the
// state; the controller feeds it events (sensors valid, a fault, a stale or
// operator-held stream) and operator commands.
//
//   event / command     from                 to
//   first valid read    INIT                 DISABLED
//   enable              DISABLED, HOLD       ENABLED  (a new enable epoch: ramp again)
//   home                DISABLED             HOMING   (a new homing epoch)
//   homing finished     HOMING               DISABLED
//   disable             ENABLED, HOLD,       DISABLED
//                       HOMING
//   hold                ENABLED              HOLD
//   estop               any                  ESTOP    (fault code kEstopCommand)
//   reset               FAULT, ESTOP         DISABLED (INIT if no valid read yet)
//   stale/held stream   ENABLED              HOLD
//   fault               DISABLED, ENABLED,   FAULT    (first fault latched until reset)
//                       HOLD, HOMING
// Anything else is refused and leaves the state unchanged.

#include <cstdint>

#include "skillsynth/rt/controller_channels.hpp"
#include "skillsynth/rt/safety_state.hpp"

namespace skillsynth::rt {

class SafetySupervisor {
 public:
  /// RT. Applies an operator command; true when it changed the state.
  bool applyCommand(CommandKind kind) noexcept;

  /// RT. The first valid sensor read: INIT -> DISABLED.
  void sensorsValid() noexcept;

  /// RT. A fault detected this cycle: -> FAULT unless already FAULT or ESTOP
  /// (the first fault is kept) or still INIT (no measurement to judge yet).
  /// True when it changed the state.
  bool raiseFault(FaultCode code, std::uint32_t joint) noexcept;

  /// RT. Stale stream or an operator hold from the stream: ENABLED -> HOLD.
  bool requestHold() noexcept;

  /// RT. Every joint of the homing is referenced: HOMING -> DISABLED.
  bool homingFinished() noexcept;

  [[nodiscard]] SafetyState state() const noexcept { return state_; }
  [[nodiscard]] FaultCode fault() const noexcept { return fault_; }
  [[nodiscard]] std::uint32_t faultJoint() const noexcept { return fault_joint_; }
  /// True in ENABLED, HOLD and HOMING: the only states with non-zero outputs.
  [[nodiscard]] bool outputsActive() const noexcept {
    return state_ == SafetyState::kEnabled || state_ == SafetyState::kHold ||
           state_ == SafetyState::kHoming;
  }
  /// Increments on every accepted enable, so a caller sees each one even when
  /// several commands arrive between two cycles.
  [[nodiscard]] std::uint64_t enableEpoch() const noexcept { return enable_epoch_; }
  /// Increments on every entry into HOLD.
  [[nodiscard]] std::uint64_t holdEpoch() const noexcept { return hold_epoch_; }
  /// Increments on every accepted home command.
  [[nodiscard]] std::uint64_t homingEpoch() const noexcept { return homing_epoch_; }

 private:
  void enterHold() noexcept;

  SafetyState state_ = SafetyState::kInit;
  FaultCode fault_ = FaultCode::kNone;
  std::uint32_t fault_joint_ = 0;
  bool sensors_valid_ = false;
  std::uint64_t enable_epoch_ = 0;
  std::uint64_t hold_epoch_ = 0;
  std::uint64_t homing_epoch_ = 0;
};

}  // namespace skillsynth::rt
