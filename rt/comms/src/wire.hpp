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
#include "skillsynth/rt/controller_io.hpp"

namespace skillsynth::rt::wire {

static_assert(skillsynth_proto_MAX_JOINTS == hal::kMaxJoints,
              "proto/idl/Common.idl MAX_JOINTS must equal hal::kMaxJoints");
static_assert(sizeof(skillsynth_proto_JointArray) == sizeof(hal::JointVector),
              "a wire joint array and a JointVector hold the same doubles");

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
