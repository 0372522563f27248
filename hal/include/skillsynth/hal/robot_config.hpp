#pragma once
// Robot description as loaded from config/*.yaml (see hal/robot_config_loader.hpp).
// Plain structs with defaults; loaded once at start-up (non-RT), then copied
// into fixed-size arrays by whoever runs on the RT thread.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace skillsynth::hal {

/// Incremental encoder on the motor shaft, read through a hardware counter.
struct EncoderConfig {
  double counts_per_rev = 4096.0;  ///< counts per motor revolution (after quadrature)
  double gear_ratio = 1.0;         ///< motor revolutions per joint revolution
  int sign = 1;                    ///< +1 or -1: counting direction vs joint direction
  double offset_rad = 0.0;         ///< joint angle at counter value 0
  unsigned counter_bits = 32;      ///< 16, 24 or 32: the counter wraps at 2^bits
};

/// A/D channel measuring motor current (bipolar range, offset binary codes).
struct AdcConfig {
  unsigned bits = 16;          ///< code range 0 .. 2^bits - 1
  double volts_min = -10.0;    ///< input voltage at code 0
  double volts_max = 10.0;     ///< input voltage at the top code
  double amps_per_volt = 1.0;  ///< current sensor gain
  double offset_a = 0.0;       ///< current reading at 0 V
};

/// Output channel: current command (A) to DAC volts or drive units.
struct OutputConfig {
  double units_per_amp = 1.0;  ///< DAC volts per ampere (amplifier) or drive units per ampere
  double min = -10.0;          ///< saturation, in output units
  double max = 10.0;
};

/// Per-actuator safety limits (joint side).
struct LimitsConfig {
  double position_min_rad = -3.14159;
  double position_max_rad = 3.14159;
  double velocity_max_rad_s = 3.0;
  double current_max_a = 1.0;  ///< PD output saturation and plausibility bound
  /// Reference acceleration bound, rad/s^2: the enable ramp and the stream
  /// are limited by it and by velocity_max_rad_s. 0 = 20 x velocity_max_rad_s
  /// (full speed in 50 ms); see accelerationMaxRadS2().
  double acceleration_max_rad_s2 = 0.0;
  /// Filtered measured current above this => FAULT current_limit.
  /// 0 = 1.5 x current_max_a; see currentFaultA().
  double current_fault_a = 0.0;
  /// I2t (thermal) limit: the current the motor carries for ever, A.
  /// 0 = 0.5 x current_max_a; see i2tContinuousA().
  double i2t_continuous_a = 0.0;
  /// ... and how long it carries current_max_a from cold, s: the I2t budget is
  /// (current_max_a^2 - i2t_continuous_a^2) * i2t_peak_time_s.
  double i2t_peak_time_s = 2.0;
};

/// The limits with their derived defaults filled in (a 0 in the struct means
/// "derive it"). Every user of these three limits calls these.
[[nodiscard]] inline double accelerationMaxRadS2(const LimitsConfig& l) noexcept {
  return l.acceleration_max_rad_s2 > 0.0 ? l.acceleration_max_rad_s2 : 20.0 * l.velocity_max_rad_s;
}
[[nodiscard]] inline double currentFaultA(const LimitsConfig& l) noexcept {
  return l.current_fault_a > 0.0 ? l.current_fault_a : 1.5 * l.current_max_a;
}
[[nodiscard]] inline double i2tContinuousA(const LimitsConfig& l) noexcept {
  return l.i2t_continuous_a > 0.0 ? l.i2t_continuous_a : 0.5 * l.current_max_a;
}

/// PD gains on the joint side: u[A] = kp (q_des - q) + kd (qd_des - qd_f) + u_ff.
struct PdGainsConfig {
  double kp_a_per_rad = 1.0;
  double kd_a_s_per_rad = 0.01;
};

/// Bench plant of one actuator (hal/mock). Joint-side quantities unless the
/// name says motor.
struct PlantConfig {
  double torque_constant_nm_per_a = 0.02;  ///< motor side
  double back_emf_v_s_per_rad = 0.02;      ///< motor side
  double winding_resistance_ohm = 5.0;
  double rotor_inertia_kg_m2 = 1e-7;    ///< motor side
  double link_inertia_kg_m2 = 1e-5;     ///< joint side, without coupled links
  double viscous_nm_s_per_rad = 1e-3;   ///< joint side
  double coulomb_nm = 1e-3;             ///< joint side
  double amplifier_gain_v_per_v = 1.0;  ///< motor volts per output unit (voltage drive)
  double adc_noise_a = 0.0;             ///< standard deviation of current noise
};

/// How an actuator's counter is referenced to the joint angle before it may
/// be enabled (docs/safety.md, Homing).
enum class HomingMethod : std::uint8_t {
  kNone = 0,      ///< the counter reads the angle at start (today's assumption): referenced at once
  kHardStop = 1,  ///< move slowly onto a mechanical stop, which then reads stop_angle_rad
  kAbsolute = 2,  ///< an absolute encoder: an offset stored per robot, checked at start
  kDrive = 3,     ///< the CiA 402 drive homes itself (homing mode 6)
};

/// Per-actuator homing parameters (robot description `homing:`).
struct HomingConfig {
  HomingMethod method = HomingMethod::kNone;
  int direction = -1;                 ///< -1: towards the lower stop, +1: the upper
  double speed_rad_s = 0.5;           ///< search and back-off speed
  double current_limit_a = 0.15;      ///< PD output bound while homing (the push on the stop)
  double stop_current_a = 0.1;        ///< the stop: |measured current| at least this ...
  double stop_velocity_rad_s = 0.05;  ///< ... and |velocity| at most this ...
  double stop_time_s = 0.04;          ///< ... for this long
  double stop_angle_rad = 0.0;        ///< what the joint reads when pressed on the stop
  double backoff_rad = 0.15;          ///< then it moves this far away from the stop
  /// Before the search the joint moves this far away from the stop (a joint
  /// that rests on its stop starts the search from here, not from on it).
  double clearance_rad = 0.2;
  /// No stop within this search travel => FAULT homing_no_stop.
  double max_travel_rad = 2.5;
  /// A stop found within this search travel (the clearance move was free, so
  /// the stop cannot be that close) => FAULT homing_jammed.
  double min_travel_rad = 0.1;
  /// Absolute method: the stored offset must put the joint within its
  /// position limits widened by this, else it stays unreferenced.
  double plausibility_rad = 0.05;
  /// Drive method (CiA 402 object 0x6098 homing method, 0x607C home offset).
  int drive_method = 0;
  double drive_offset_rad = 0.0;
};

[[nodiscard]] constexpr const char* toString(HomingMethod m) noexcept {
  switch (m) {
    case HomingMethod::kNone:
      return "none";
    case HomingMethod::kHardStop:
      return "hard_stop";
    case HomingMethod::kAbsolute:
      return "absolute";
    case HomingMethod::kDrive:
      return "drive";
  }
  return "unknown";
}

/// One actuated joint: the unit the PD loop controls.
struct ActuatorConfig {
  std::string name;
  EncoderConfig encoder;
  AdcConfig adc;
  OutputConfig output;
  LimitsConfig limits;
  PdGainsConfig gains;
  PlantConfig plant;
  HomingConfig homing;
};

/// A kinematic joint driven by an actuator through a fixed ratio (Gifu distal
/// joints follow the middle joint): q_joint = ratio * q_actuator.
struct CouplingConfig {
  std::string joint;     ///< the kinematic joint that follows
  std::string actuator;  ///< the actuator it follows
  double ratio = 1.0;
  double link_inertia_kg_m2 = 0.0;  ///< inertia the coupled link adds (plant)
};

/// Supervisor and loop timing.
struct SafetyConfig {
  double setpoint_timeout_s = 0.2;        ///< older setpoint => HOLD
  unsigned overrun_fault_limit = 5;       ///< consecutive overruns => FAULT
  double encoder_jump_rad = 0.5;          ///< per-cycle change above this => FAULT
  double stuck_encoder_time_s = 0.2;      ///< no count change while commanded above ...
  double stuck_encoder_current_a = 0.0;   ///< ... this current => FAULT (0 = half the limit)
  double position_margin_rad = 0.05;      ///< beyond the position limit by this => FAULT
  double enable_ramp_s = 0.5;             ///< after enable, blend from measured to stream
  double hold_damping_a_s_per_rad = 0.0;  ///< extra damping in HOLD (0 = use kd)
  /// One stall (a cycle starting this much later than its deadline, skipped
  /// periods included) => FAULT stall. Bounded by the loader to 1 ms .. 10 s.
  double stall_fault_s = 0.05;
  /// Consecutive cycles an actuator may deliver no data (lost frames) before
  /// FAULT lost_frames naming it; 0 = none tolerated.
  unsigned lost_frame_tolerance = 2;
  /// Time constant of the measured-current filter of the current limit, s.
  double current_filter_s = 0.01;
};

struct RobotConfig {
  std::string name;
  std::string source_file;  ///< where it was loaded from, for messages
  std::int64_t period_ns = 2'000'000;
  int rt_priority = 80;              ///< SCHED_FIFO
  int cpu = -1;                      ///< affinity; -1 = none
  double velocity_filter_hz = 50.0;  ///< cut-off of the first-order velocity filter
  double max_overshoot_rad = 0.02;   ///< bound the step test checks against
  SafetyConfig safety;
  std::vector<ActuatorConfig> actuators;
  std::vector<std::string> joints;  ///< kinematic joint names (actuators + coupled)
  std::vector<CouplingConfig> couplings;
  /// Homing order: groups of actuator indices homed together, one group after
  /// the other (`homing_sequence:`, names in the YAML). Actuators that need
  /// homing and are in no group form one last group. Empty: all at once.
  std::vector<std::vector<std::size_t>> homing_sequence;
};

}  // namespace skillsynth::hal
