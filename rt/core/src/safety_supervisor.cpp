#include "skillsynth/rt/safety_supervisor.hpp"

namespace skillsynth::rt {

bool SafetySupervisor::applyCommand(CommandKind kind) noexcept {
  switch (kind) {
    case CommandKind::kEnable:
      if ((state_ == SafetyState::kDisabled || state_ == SafetyState::kHold) && sensors_valid_) {
        state_ = SafetyState::kEnabled;
        ++enable_epoch_;
        return true;
      }
      return false;
    case CommandKind::kHome:
      if (state_ == SafetyState::kDisabled && sensors_valid_) {
        state_ = SafetyState::kHoming;
        ++homing_epoch_;
        return true;
      }
      return false;
    case CommandKind::kDisable:
      if (state_ == SafetyState::kEnabled || state_ == SafetyState::kHold ||
          state_ == SafetyState::kHoming) {
        state_ = SafetyState::kDisabled;
        return true;
      }
      return false;
    case CommandKind::kHold:
      if (state_ == SafetyState::kEnabled) {
        enterHold();
        return true;
      }
      return false;
    case CommandKind::kEstop:
      if (state_ == SafetyState::kEstop) {
        return false;
      }
      state_ = SafetyState::kEstop;
      fault_ = FaultCode::kEstopCommand;
      fault_joint_ = 0;
      return true;
    case CommandKind::kReset:
      if (state_ == SafetyState::kFault || state_ == SafetyState::kEstop) {
        state_ = sensors_valid_ ? SafetyState::kDisabled : SafetyState::kInit;
        fault_ = FaultCode::kNone;
        fault_joint_ = 0;
        return true;
      }
      return false;
  }
  return false;
}

void SafetySupervisor::sensorsValid() noexcept {
  sensors_valid_ = true;
  if (state_ == SafetyState::kInit) {
    state_ = SafetyState::kDisabled;
  }
}

bool SafetySupervisor::raiseFault(FaultCode code, std::uint32_t joint) noexcept {
  if (state_ == SafetyState::kFault || state_ == SafetyState::kEstop ||
      state_ == SafetyState::kInit || code == FaultCode::kNone) {
    return false;
  }
  state_ = SafetyState::kFault;
  fault_ = code;
  fault_joint_ = joint;
  return true;
}

bool SafetySupervisor::requestHold() noexcept {
  if (state_ != SafetyState::kEnabled) {
    return false;
  }
  enterHold();
  return true;
}

bool SafetySupervisor::homingFinished() noexcept {
  if (state_ != SafetyState::kHoming) {
    return false;
  }
  state_ = SafetyState::kDisabled;
  return true;
}

void SafetySupervisor::enterHold() noexcept {
  state_ = SafetyState::kHold;
  ++hold_epoch_;
}

}  // namespace skillsynth::rt
