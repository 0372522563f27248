#pragma once
// Per-cycle plausibility and limit checks that lead to FAULT. The controller
// decodes the sensors and hands each actuator's measurements here; the
// monitor keeps the little state the checks need (stuck-encoder timers, the
// consecutive-overrun count) in fixed arrays.
//
// Checks per actuator, first failure wins, in this order:
//   ADC saturation   the current's A/D code is at either end of its range
//                    (or the HAL flags the actuator kSaturated)
//   current limit    |i_f| > limits.current_fault_a, i_f the measured current
//                    through a first-order filter (safety.current_filter_s)
//   I2t              integral of (i_f^2 - i2t_continuous_a^2) dt, floored at
//                    0, above (current_max_a^2 - i2t_continuous_a^2) *
//                    i2t_peak_time_s: the motor's thermal budget
//   encoder jump     |q_k - q_{k-1}| > safety.encoder_jump_rad
//   position limit   q beyond [min, max] by more than safety.position_margin_rad
//   velocity limit   |qd_f| > limits.velocity_max_rad_s
//   stuck encoder    counts unchanged for safety.stuck_encoder_time_s (measured
//                    from the last cycle they moved) while
//                    |command| > safety.stuck_encoder_current_a (0: half the
//                    current limit); armed only while outputs are active
// and per cycle: more than safety.overrun_fault_limit consecutive overruns,
// and one stall: a cycle starting more than safety.stall_fault_s after its
// deadline (skipped periods included), however many cycles are on time after.
// Every comparison is written so that NaN fails it (!(x <= limit)).

#include <cstdint>

#include "skillsynth/hal/joint_types.hpp"
#include "skillsynth/hal/robot_config.hpp"
#include "skillsynth/rt/safety_state.hpp"

namespace skillsynth::rt {

/// One actuator's measurements of this cycle, as the checks need them.
struct JointMeasurement {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;  ///< filtered
  double step_rad = 0.0;        ///< change of position since the previous cycle
  bool counts_changed = false;  ///< raw encoder counter differs from the previous cycle
  bool adc_saturated = false;
  double command_a = 0.0;  ///< current commanded during the cycle that just ended
};

class FaultMonitor {
 public:
  FaultMonitor() = default;
  /// Non-RT. Copies the limits of `config`; throws std::invalid_argument when
  /// it has more than hal::kMaxJoints actuators.
  explicit FaultMonitor(const hal::RobotConfig& config);

  /// RT. Counts this cycle's overrun flag; true once more than the configured
  /// number of consecutive cycles were overruns.
  [[nodiscard]] bool overrunFault(bool overrun) noexcept;

  /// RT. True when a cycle started `late_ns` after its deadline is a stall.
  [[nodiscard]] bool stallFault(std::int64_t late_ns) const noexcept {
    return !(late_ns <= stall_ns_);
  }

  /// RT. Checks actuator `joint` at RT time `now_ns`. `stuck_armed`: the
  /// outputs are active (ENABLED/HOLD/HOMING); when false the stuck timer
  /// restarts. `check_position`: false while the angle is not referenced
  /// (homing), when the position limit cannot be judged.
  [[nodiscard]] FaultCode checkJoint(std::uint32_t joint, const JointMeasurement& m,
                                     bool stuck_armed, std::int64_t now_ns,
                                     bool check_position = true) noexcept;

  /// RT. Feeds one fresh current measurement of actuator `joint` (A) into its
  /// filter and I2t budget. Called every cycle with data, in every state: a
  /// motor heats and cools whether or not the loop commands it.
  void trackCurrent(std::uint32_t joint, double current_a) noexcept;

  /// RT. Restarts every stuck-encoder timer (e.g. after a reset).
  void resetTimers() noexcept;

  /// Filtered current and spent I2t of actuator `joint` (A, A^2 s).
  [[nodiscard]] double filteredCurrentA(std::uint32_t joint) const noexcept {
    return filtered_current_a_[joint];
  }
  [[nodiscard]] double i2tA2s(std::uint32_t joint) const noexcept { return i2t_a2s_[joint]; }
  [[nodiscard]] double i2tBudgetA2s(std::uint32_t joint) const noexcept {
    return i2t_budget_a2s_[joint];
  }

  [[nodiscard]] std::uint32_t consecutiveOverruns() const noexcept { return consecutive_overruns_; }

 private:
  std::uint32_t joint_count_ = 0;
  hal::JointVector position_low_rad_{};   // min - margin
  hal::JointVector position_high_rad_{};  // max + margin
  hal::JointVector velocity_max_rad_s_{};
  hal::JointVector stuck_current_a_{};
  hal::JointVector current_fault_a_{};
  hal::JointVector i2t_continuous_a2_{};  // continuous current squared
  hal::JointVector i2t_budget_a2s_{};
  hal::JointVector filtered_current_a_{};
  hal::JointVector i2t_a2s_{};
  double current_alpha_ = 1.0;  // first-order filter gain per cycle
  double period_s_ = 0.0;
  std::int64_t stall_ns_ = 0;
  double encoder_jump_rad_ = 0.0;
  std::int64_t stuck_time_ns_ = 0;
  std::uint32_t overrun_limit_ = 0;
  std::uint32_t consecutive_overruns_ = 0;
  hal::PerJoint<std::int64_t> stuck_since_ns_{};
  hal::PerJoint<bool> stuck_timing_{};  // stuck_since_ns_ holds a time
};

}  // namespace skillsynth::rt
