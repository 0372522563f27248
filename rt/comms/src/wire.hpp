#pragma once
// Conversions between the DDS samples (proto/, generated C) and the RT
// channel types. Comms thread only; noexcept, no allocation.

#include <cstdint>
#include <string_view>

#include "skillsynth/hal/joint_types.hpp"
#include "skillsynth/proto/ControllerCommand.h"
#include "skillsynth/proto/ControllerStatus.h"
#include "skillsynth/proto/JointSetpoint.h"
#include "skillsynth/proto/JointState.h"
#include "skillsynth/rt/controller_channels.hpp"

namespace skillsynth::rt::wire {

static_assert(skillsynth_proto_MAX_JOINTS == hal::kMaxJoints,
              "proto/idl/Common.idl MAX_JOINTS must equal hal::kMaxJoints");
static_assert(sizeof(skillsynth_proto_JointArray) == sizeof(hal::JointVector),
              "a wire joint array and a JointVector hold the same doubles");

static_assert(skillsynth_proto_SAFETY_STATE_ENABLED == static_cast<int>(SafetyState::kEnabled) &&
                  skillsynth_proto_SAFETY_STATE_HOLD == static_cast<int>(SafetyState::kHold) &&
                  skillsynth_proto_SAFETY_STATE_ESTOP == static_cast<int>(SafetyState::kEstop) &&
                  skillsynth_proto_SAFETY_STATE_FAULT == static_cast<int>(SafetyState::kFault) &&
                  skillsynth_proto_SAFETY_STATE_DISABLED ==
                      static_cast<int>(SafetyState::kDisabled) &&
                  skillsynth_proto_SAFETY_STATE_HOMING == static_cast<int>(SafetyState::kHoming),
              "proto safety-state numbering must follow rt::SafetyState");
static_assert(skillsynth_proto_COMMAND_ESTOP == static_cast<int>(CommandKind::kEstop) &&
                  skillsynth_proto_COMMAND_RESET == static_cast<int>(CommandKind::kReset) &&
                  skillsynth_proto_COMMAND_HOME == static_cast<int>(CommandKind::kHome) &&
                  skillsynth_proto_COMMAND_ENABLE == static_cast<int>(CommandKind::kEnable),
              "proto command numbering must follow rt::CommandKind");
static_assert(skillsynth_proto_SETPOINT_MODE_HOLD == static_cast<int>(SetpointMode::kHold),
              "proto setpoint modes must follow rt::SetpointMode");

/// True when a sample's robot id addresses `robot` ("" addresses every robot).
[[nodiscard]] bool addressesRobot(const char* wire_id, std::string_view robot) noexcept;

/// Copies a bounded string into a fixed char array, truncating, NUL-terminated.
template <std::size_t N>
void copyText(char (&out)[N], std::string_view text) noexcept {
  const std::size_t n = text.size() < N - 1 ? text.size() : N - 1;
  for (std::size_t i = 0; i < n; ++i) {
    out[i] = text[i];
  }
  out[n] = '\0';
}

/// Wire setpoint -> channel setpoint; the mode octet is carried as is so the
/// validator can reject an unknown one. Joint arrays are copied whole.
void fromWire(const skillsynth_proto_JointSetpoint& in, Setpoint& out) noexcept;

/// Wire command -> channel command; false for an unknown kind.
[[nodiscard]] bool fromWire(const skillsynth_proto_ControllerCommand& in, Command& out) noexcept;

/// Channel state sample -> wire state; `received_ns` is when the comms thread
/// took the setpoint in force (0 unknown).
void toWire(const StateSample& in, std::string_view robot, std::int64_t received_ns,
            skillsynth_proto_JointState& out) noexcept;

}  // namespace skillsynth::rt::wire
