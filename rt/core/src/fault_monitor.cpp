#include "skillsynth/rt/fault_monitor.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace skillsynth::rt {

FaultMonitor::FaultMonitor(const hal::RobotConfig& config) {
  if (config.actuators.size() > hal::kMaxJoints) {
    throw std::invalid_argument("robot '" + config.name +
                                "': " + std::to_string(config.actuators.size()) +
                                " actuators, at most " + std::to_string(hal::kMaxJoints));
  }
  const hal::SafetyConfig& safety = config.safety;
  joint_count_ = static_cast<std::uint32_t>(config.actuators.size());
  for (std::size_t i = 0; i < config.actuators.size(); ++i) {
    const hal::LimitsConfig& limits = config.actuators[i].limits;
    position_low_rad_[i] = limits.position_min_rad - safety.position_margin_rad;
    position_high_rad_[i] = limits.position_max_rad + safety.position_margin_rad;
    velocity_max_rad_s_[i] = limits.velocity_max_rad_s;
    stuck_current_a_[i] = safety.stuck_encoder_current_a > 0.0 ? safety.stuck_encoder_current_a
                                                               : 0.5 * limits.current_max_a;
  }
  encoder_jump_rad_ = safety.encoder_jump_rad;
  stuck_time_ns_ = static_cast<std::int64_t>(std::llround(safety.stuck_encoder_time_s * 1e9));
  overrun_limit_ = safety.overrun_fault_limit;
}

bool FaultMonitor::overrunFault(bool overrun) noexcept {
  consecutive_overruns_ = overrun ? consecutive_overruns_ + 1 : 0;
  return consecutive_overruns_ > overrun_limit_;
}

FaultCode FaultMonitor::checkJoint(std::uint32_t joint, const JointMeasurement& m, bool stuck_armed,
                                   std::int64_t now_ns) noexcept {
  if (joint >= joint_count_) {
    return FaultCode::kNone;
  }
  // Stuck timer first, so it keeps time whatever else is reported. The
  // reference point is the last cycle the condition did not hold (the counts
  // moved, or the command was small, or outputs were off).
  const bool stuck_condition =
      stuck_armed && !m.counts_changed && std::abs(m.command_a) > stuck_current_a_[joint];
  if (!stuck_condition || !stuck_timing_[joint]) {
    stuck_since_ns_[joint] = now_ns;
    stuck_timing_[joint] = true;
  }

  if (m.adc_saturated) {
    return FaultCode::kAdcSaturation;
  }
  if (std::abs(m.step_rad) > encoder_jump_rad_) {
    return FaultCode::kEncoderJump;
  }
  if (m.position_rad < position_low_rad_[joint] || m.position_rad > position_high_rad_[joint]) {
    return FaultCode::kPositionLimit;
  }
  if (std::abs(m.velocity_rad_s) > velocity_max_rad_s_[joint]) {
    return FaultCode::kVelocityLimit;
  }
  if (stuck_condition && now_ns - stuck_since_ns_[joint] >= stuck_time_ns_) {
    return FaultCode::kEncoderStuck;
  }
  return FaultCode::kNone;
}

void FaultMonitor::resetTimers() noexcept {
  for (std::uint32_t i = 0; i < joint_count_; ++i) {
    stuck_timing_[i] = false;
  }
}

}  // namespace skillsynth::rt
