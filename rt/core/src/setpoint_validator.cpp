#include "skillsynth/rt/setpoint_validator.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace skillsynth::rt {

SetpointLimits setpointLimitsFrom(const hal::RobotConfig& config) {
  if (config.actuators.size() > hal::kMaxJoints) {
    throw std::invalid_argument("robot '" + config.name +
                                "': " + std::to_string(config.actuators.size()) +
                                " actuators, at most " + std::to_string(hal::kMaxJoints));
  }
  SetpointLimits limits;
  limits.joint_count = static_cast<std::uint32_t>(config.actuators.size());
  for (std::size_t i = 0; i < config.actuators.size(); ++i) {
    const hal::LimitsConfig& l = config.actuators[i].limits;
    limits.position_min_rad[i] = l.position_min_rad;
    limits.position_max_rad[i] = l.position_max_rad;
    limits.velocity_max_rad_s[i] = l.velocity_max_rad_s;
    limits.current_max_a[i] = l.current_max_a;
  }
  return limits;
}

SetpointVerdict validateSetpoint(const Setpoint& setpoint, const SetpointLimits& limits,
                                 std::uint64_t last_sequence, std::uint32_t* bad_joint) noexcept {
  if (setpoint.joint_count != limits.joint_count || setpoint.joint_count > hal::kMaxJoints) {
    return SetpointVerdict::kJointCount;
  }
  if (setpoint.mode != SetpointMode::kPosition && setpoint.mode != SetpointMode::kHold) {
    return SetpointVerdict::kUnknownMode;
  }
  const std::uint32_t n = setpoint.joint_count;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!std::isfinite(setpoint.position_rad[i]) || !std::isfinite(setpoint.velocity_rad_s[i]) ||
        !std::isfinite(setpoint.feedforward_a[i])) {
      if (bad_joint != nullptr) {
        *bad_joint = i;
      }
      return SetpointVerdict::kNotFinite;
    }
  }
  if (setpoint.stamp_ns < 0) {
    return SetpointVerdict::kBadStamp;
  }
  if (setpoint.sequence <= last_sequence) {
    return SetpointVerdict::kStaleSequence;
  }
  if (setpoint.mode == SetpointMode::kHold) {
    return SetpointVerdict::kOk;
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    const double q = setpoint.position_rad[i];
    if (!(q >= limits.position_min_rad[i] && q <= limits.position_max_rad[i])) {
      if (bad_joint != nullptr) {
        *bad_joint = i;
      }
      return SetpointVerdict::kPositionLimit;
    }
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!(std::abs(setpoint.velocity_rad_s[i]) <= limits.velocity_max_rad_s[i])) {
      if (bad_joint != nullptr) {
        *bad_joint = i;
      }
      return SetpointVerdict::kVelocityLimit;
    }
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!(std::abs(setpoint.feedforward_a[i]) <= limits.current_max_a[i])) {
      if (bad_joint != nullptr) {
        *bad_joint = i;
      }
      return SetpointVerdict::kFeedforwardLimit;
    }
  }
  return SetpointVerdict::kOk;
}

}  // namespace skillsynth::rt
