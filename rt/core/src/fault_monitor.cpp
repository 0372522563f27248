#include "skillsynth/rt/fault_monitor.hpp"

#include <algorithm>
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
    current_fault_a_[i] = hal::currentFaultA(limits);
    const double continuous_a = hal::i2tContinuousA(limits);
    i2t_continuous_a2_[i] = continuous_a * continuous_a;
    i2t_budget_a2s_[i] =
        std::max(limits.current_max_a * limits.current_max_a - i2t_continuous_a2_[i], 0.0) *
        limits.i2t_peak_time_s;
  }
  period_s_ = static_cast<double>(config.period_ns) * 1e-9;
  // Exact discretisation of a first-order lag at the loop period.
  current_alpha_ =
      safety.current_filter_s > 0.0 ? 1.0 - std::exp(-period_s_ / safety.current_filter_s) : 1.0;
  stall_ns_ = static_cast<std::int64_t>(std::llround(safety.stall_fault_s * 1e9));
  encoder_jump_rad_ = safety.encoder_jump_rad;
  stuck_time_ns_ = static_cast<std::int64_t>(std::llround(safety.stuck_encoder_time_s * 1e9));
  overrun_limit_ = safety.overrun_fault_limit;
}

bool FaultMonitor::overrunFault(bool overrun) noexcept {
  consecutive_overruns_ = overrun ? consecutive_overruns_ + 1 : 0;
  return consecutive_overruns_ > overrun_limit_;
}

FaultCode FaultMonitor::checkJoint(std::uint32_t joint, const JointMeasurement& m, bool stuck_armed,
                                   std::int64_t now_ns, bool check_position) noexcept {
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

  const double i_f = filtered_current_a_[joint];
  const double spent = i2t_a2s_[joint];
  if (m.adc_saturated) {
    return FaultCode::kAdcSaturation;
  }
  if (!(std::abs(i_f) <= current_fault_a_[joint])) {
    return FaultCode::kCurrentLimit;
  }
  if (!(spent <= i2t_budget_a2s_[joint])) {
    return FaultCode::kI2t;
  }
  if (!(std::abs(m.step_rad) <= encoder_jump_rad_)) {
    return FaultCode::kEncoderJump;
  }
  if (check_position && !(m.position_rad >= position_low_rad_[joint] &&
                          m.position_rad <= position_high_rad_[joint])) {
    return FaultCode::kPositionLimit;
  }
  if (!(std::abs(m.velocity_rad_s) <= velocity_max_rad_s_[joint])) {
    return FaultCode::kVelocityLimit;
  }
  if (stuck_condition && now_ns - stuck_since_ns_[joint] >= stuck_time_ns_) {
    return FaultCode::kEncoderStuck;
  }
  return FaultCode::kNone;
}

void FaultMonitor::trackCurrent(std::uint32_t joint, double current_a) noexcept {
  if (joint >= joint_count_) {
    return;
  }
  double& i_f = filtered_current_a_[joint];
  double& spent = i2t_a2s_[joint];
  if (std::isnan(current_a)) {
    // Not a measurement: counts as over every limit until a real one comes.
    i_f = current_a;
    return;
  }
  if (std::isnan(i_f)) {
    i_f = current_a;
  }
  i_f += current_alpha_ * (current_a - i_f);
  spent = std::max(spent + (i_f * i_f - i2t_continuous_a2_[joint]) * period_s_, 0.0);
}

void FaultMonitor::resetTimers() noexcept {
  for (std::uint32_t i = 0; i < joint_count_; ++i) {
    stuck_timing_[i] = false;
  }
}

}  // namespace skillsynth::rt
