#pragma once
// A two-actuator robot and a cycle-by-cycle driver for Controller tests: the
// test sets joint positions and raw codes, the bench builds the sensor frame
// and advances the clock by one period per cycle.

#include <cstdint>

#include "skillsynth/hal/conversions.hpp"
#include "skillsynth/hal/robot_config.hpp"
#include "skillsynth/rt/controller.hpp"

namespace skillsynth::rt::testing {

inline constexpr std::int64_t kMs = 1'000'000;
inline constexpr std::int64_t kPeriodNs = 2 * kMs;

inline hal::RobotConfig benchRobot() {
  hal::RobotConfig config;
  config.name = "bench";
  config.period_ns = kPeriodNs;
  config.velocity_filter_hz = 50.0;
  config.safety.setpoint_timeout_s = 0.2;
  config.safety.overrun_fault_limit = 5;
  config.safety.encoder_jump_rad = 0.5;
  config.safety.stuck_encoder_time_s = 1000.0;  // the bench never moves by itself
  config.safety.stuck_encoder_current_a = 0.0;
  config.safety.position_margin_rad = 0.05;
  config.safety.enable_ramp_s = 0.5;
  config.safety.hold_damping_a_s_per_rad = 0.0;
  config.actuators.resize(2);
  for (auto& a : config.actuators) {
    a.encoder.counts_per_rev = 4096.0;
    a.encoder.gear_ratio = 100.0;
    a.encoder.counter_bits = 32;
    a.adc.bits = 16;
    a.adc.volts_min = -10.0;
    a.adc.volts_max = 10.0;
    a.adc.amps_per_volt = 0.5;
    a.output.units_per_amp = 2.0;
    a.output.min = -10.0;
    a.output.max = 10.0;
    a.limits.position_min_rad = -1.5;
    a.limits.position_max_rad = 1.5;
    a.limits.velocity_max_rad_s = 3.0;
    a.limits.current_max_a = 2.0;
    a.gains.kp_a_per_rad = 5.0;
    a.gains.kd_a_s_per_rad = 0.1;
  }
  config.actuators[0].name = "a0";
  config.actuators[1].name = "a1";
  return config;
}

class ControllerBench {
 public:
  explicit ControllerBench(const hal::RobotConfig& config = benchRobot(),
                           InterpolationMode mode = InterpolationMode::kHold)
      : config_(config), controller_(config, ControllerOptions{mode}) {
    frame_.actuator_count = config.actuators.size();
    for (std::size_t i = 0; i < config.actuators.size(); ++i) {
      setPosition(i, 0.0);
      frame_.adc_codes[i] = hal::adcCodeFromCurrent(config.actuators[i].adc, 0.0);
    }
  }

  /// Joint angle the next frames report (quantised by the encoder).
  void setPosition(std::size_t i, double q_rad) {
    frame_.encoder_counts[i] = hal::countsFromJointRad(config_.actuators[i].encoder, q_rad);
  }
  void setCounts(std::size_t i, std::uint32_t counts) { frame_.encoder_counts[i] = counts; }
  [[nodiscard]] std::uint32_t counts(std::size_t i) const { return frame_.encoder_counts[i]; }
  void setAdcCode(std::size_t i, std::int32_t code) { frame_.adc_codes[i] = code; }
  hal::SensorFrame& frame() { return frame_; }

  /// One cycle at the current time, then the clock advances one period.
  void cycle(hal::HalStatus status = hal::HalStatus::kOk, bool overrun = false) {
    frame_.stamp_ns = static_cast<std::uint64_t>(now_ns_);
    controller_.cycle(frame_, status, overrun, now_ns_, outputs_, state_);
    last_ns_ = now_ns_;
    now_ns_ += kPeriodNs;
  }
  /// One cycle whose sensors were sampled at `sample_ns` (the HAL's stamp),
  /// run at the current RT time; then the clock advances one period.
  void cycleSampledAt(std::int64_t sample_ns) {
    frame_.stamp_ns = static_cast<std::uint64_t>(sample_ns);
    controller_.cycle(frame_, hal::HalStatus::kOk, false, now_ns_, outputs_, state_);
    last_ns_ = now_ns_;
    now_ns_ += kPeriodNs;
  }
  /// Moves the RT clock without a cycle (a late or early wake-up).
  void shiftClock(std::int64_t ns) { now_ns_ += ns; }
  void cycles(int n) {
    for (int k = 0; k < n; ++k) {
      cycle();
    }
  }

  /// The executive skipped `n` periods (a late cycle): time moves, no cycle runs.
  void skipPeriods(int n) { now_ns_ += n * kPeriodNs; }

  void command(CommandKind kind) { controller_.applyCommand({kind, ++command_sequence_}); }

  /// Offers a position setpoint (both joints) stamped `stamp_ns` on the source clock, now.
  void offer(double q0, double q1, std::int64_t stamp_ns,
             SetpointMode mode = SetpointMode::kPosition) {
    Setpoint sp;
    sp.sequence = ++setpoint_sequence_;
    sp.stamp_ns = stamp_ns;
    sp.mode = mode;
    sp.joint_count = static_cast<std::uint32_t>(config_.actuators.size());
    sp.position_rad[0] = q0;
    sp.position_rad[1] = q1;
    controller_.offerSetpoint(sp, now_ns_);
  }
  void offerSetpoint(const Setpoint& sp) { controller_.offerSetpoint(sp, now_ns_); }

  [[nodiscard]] SafetyState state() const { return controller_.status().state; }
  [[nodiscard]] const StatusSnapshot& status() const { return controller_.status(); }
  [[nodiscard]] const StateSample& sample() const { return state_; }
  [[nodiscard]] const hal::OutputFrame& outputs() const { return outputs_; }
  [[nodiscard]] bool outputsZero() const {
    for (std::size_t i = 0; i < outputs_.actuator_count; ++i) {
      if (outputs_.output[i] != 0.0) {
        return false;
      }
    }
    return true;
  }
  /// RT time of the next cycle / of the last one.
  [[nodiscard]] std::int64_t now() const { return now_ns_; }
  [[nodiscard]] std::int64_t lastCycleNs() const { return last_ns_; }
  [[nodiscard]] const hal::RobotConfig& config() const { return config_; }
  [[nodiscard]] std::uint64_t commandSequence() const { return command_sequence_; }
  [[nodiscard]] std::uint64_t setpointSequence() const { return setpoint_sequence_; }
  Controller& controller() { return controller_; }

 private:
  hal::RobotConfig config_;
  Controller controller_;
  hal::SensorFrame frame_{};
  hal::OutputFrame outputs_{};
  StateSample state_{};
  std::int64_t now_ns_ = 1'000 * kMs;  // RT clock: an arbitrary origin
  std::int64_t last_ns_ = 0;
  std::uint64_t command_sequence_ = 0;
  std::uint64_t setpoint_sequence_ = 0;
};

}  // namespace skillsynth::rt::testing
