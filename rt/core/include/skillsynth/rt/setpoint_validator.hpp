#pragma once
// Validation of one setpoint before it may reach the RT side (docs/architecture.md,
// Safety: "every setpoint is validated (finite, joint count, limits) before it
// can reach the PD; a rejected sample is counted, never applied"). The comms
// thread calls validateSetpoint() on every received sample; only kOk samples
// are written into the setpoint mailbox.

#include <cstdint>
#include <string_view>

#include "skillsynth/hal/joint_types.hpp"
#include "skillsynth/hal/robot_config.hpp"
#include "skillsynth/rt/controller_channels.hpp"

namespace skillsynth::rt {

/// Outcome of validateSetpoint(). The first failed check wins, in this order:
/// joint count, mode, finiteness, stamp, stale sequence, position, velocity,
/// feed-forward.
enum class SetpointVerdict : std::uint8_t {
  kOk = 0,
  kNotFinite = 1,         ///< a position, velocity or feed-forward is NaN or infinite
  kJointCount = 2,        ///< joint_count differs from the robot's actuator count
  kPositionLimit = 3,     ///< a position outside [position_min_rad, position_max_rad]
  kVelocityLimit = 4,     ///< |velocity| above velocity_max_rad_s
  kStaleSequence = 5,     ///< sequence not above the last accepted one
  kUnknownMode = 6,       ///< mode is not a SetpointMode value (corrupt wire data)
  kFeedforwardLimit = 7,  ///< |feed-forward| above the actuator's current_max_a
  kBadStamp = 8,          ///< stamp_ns negative: not a CLOCK_MONOTONIC value
};

[[nodiscard]] constexpr std::string_view toString(SetpointVerdict v) noexcept {
  switch (v) {
    case SetpointVerdict::kOk:
      return "ok";
    case SetpointVerdict::kNotFinite:
      return "not_finite";
    case SetpointVerdict::kJointCount:
      return "joint_count";
    case SetpointVerdict::kPositionLimit:
      return "position_limit";
    case SetpointVerdict::kVelocityLimit:
      return "velocity_limit";
    case SetpointVerdict::kStaleSequence:
      return "stale_sequence";
    case SetpointVerdict::kUnknownMode:
      return "unknown_mode";
    case SetpointVerdict::kFeedforwardLimit:
      return "feedforward_limit";
    case SetpointVerdict::kBadStamp:
      return "bad_stamp";
  }
  return "unknown";
}

/// The limits a setpoint is checked against, copied out of a RobotConfig once
/// (fixed size, so validation never touches the config's std::vector).
struct SetpointLimits {
  std::uint32_t joint_count = 0;  ///< actuators of the robot
  hal::JointVector position_min_rad{};
  hal::JointVector position_max_rad{};
  hal::JointVector velocity_max_rad_s{};
  hal::JointVector current_max_a{};  ///< bound of the feed-forward
};

/// Builds the limits of `config`'s actuators. Non-RT (set-up); throws
/// std::invalid_argument when the config has more than hal::kMaxJoints actuators.
[[nodiscard]] SetpointLimits setpointLimitsFrom(const hal::RobotConfig& config);

/// Checks `setpoint` against `limits`. `last_sequence` is the sequence of the
/// last accepted setpoint, 0 before the first: sequences start at 1 and must
/// strictly increase (0 is reserved for "none", so a sequence of 0 is always
/// stale). A setpoint of mode kHold only needs a valid count, mode, finite
/// fields and a fresh sequence: its positions are not used.
/// `bad_joint`, when not null, receives the index of the offending joint for
/// kNotFinite, kPositionLimit and kVelocityLimit (untouched otherwise).
/// Any thread; noexcept, no allocation.
[[nodiscard]] SetpointVerdict validateSetpoint(const Setpoint& setpoint,
                                               const SetpointLimits& limits,
                                               std::uint64_t last_sequence,
                                               std::uint32_t* bad_joint = nullptr) noexcept;

}  // namespace skillsynth::rt
