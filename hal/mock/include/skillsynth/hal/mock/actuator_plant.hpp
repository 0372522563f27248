#pragma once
// Physics of one bench actuator: a voltage-driven DC motor through a gear onto a
// rigid joint with viscous and Coulomb friction and two hard stops.
//
//   V = amplifier_gain * output                        motor terminal volts
//   i = (V - ke * N * qd) / R                          winding current, A
//   J qdd = N kt i - b qd - f_c - tau_stop             joint side
//   J = J_link + N^2 J_rotor + sum(ratio^2 J_coupled)
//
// The winding inductance is left out: L/R of a small coreless DC motor is tens
// of microseconds, two orders below the 2 ms loop period and below the
// integration sub-step, so the current is in quasi-steady state at every
// sub-step.
//
// Integration, per sub-step h: the velocity is advanced implicitly (backward
// Euler) in every velocity- and position-dependent term, then the position
// semi-implicitly, q += h * qd_new. Why this and not RK2:
//  - Coulomb friction is set-valued at qd = 0. Solved implicitly it becomes a
//    1-D complementarity problem with a closed-form answer (stick when the
//    friction can absorb the step's impulse, else slide with f_c opposing):
//    a joint at rest under |tau| <= f_c stays exactly at rest, no chattering.
//    An explicit scheme needs a smoothing band or a stick-state machine.
//  - Back-EMF damping (N^2 kt ke / R), viscous friction and the stiff stop
//    spring-damper are then unconditionally stable whatever the sub-step.
// The price is first order accuracy: relative error about h / (2 tau) on the
// mechanical time constant tau = J / b (under 1e-3 for the nominal Gifu plant).

#include <cstddef>

#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::hal::mock {

/// Joint-side lumped parameters of one actuator, derived from its config.
struct ActuatorPlantParams {
  double inertia_kg_m2 = 1e-5;             ///< J, joint side, including rotor and coupled links
  double viscous_nm_s_per_rad = 0.0;       ///< b, joint side
  double coulomb_nm = 0.0;                 ///< f_c, joint side
  double torque_constant_nm_per_a = 0.02;  ///< kt, motor side
  double back_emf_v_s_per_rad = 0.02;      ///< ke, motor side
  double winding_resistance_ohm = 5.0;     ///< R
  double gear_ratio = 1.0;                 ///< N: motor radians per joint radian
  double amplifier_gain_v_per_v = 1.0;     ///< motor volts per output unit
  double output_min = -10.0;               ///< DAC range, output units
  double output_max = 10.0;
  double stop_min_rad = -1e9;  ///< hard stop positions (limit -/+ margin)
  double stop_max_rad = 1e9;
  double stop_stiffness_nm_per_rad = 0.0;
  double stop_damping_nm_s_per_rad = 0.0;
};

/// Hard-stop shape, shared by every actuator of a plant.
struct HardStopOptions {
  double margin_rad = 0.1;  ///< stops sit this far beyond the position limits
  /// Stiffness is chosen so that the stall torque at full output presses this
  /// far into a stop.
  double penetration_at_stall_rad = 0.001;
  double damping_ratio = 1.0;  ///< of the stop's spring-damper with the joint inertia
};

/// Builds the lumped parameters of actuator `index` from `config` (coupled link
/// inertia included, stops placed). Non-RT. Throws std::invalid_argument naming
/// the field when a value cannot describe a plant (R <= 0, J <= 0, ...).
[[nodiscard]] ActuatorPlantParams plantParamsFromConfig(const RobotConfig& config,
                                                        std::size_t index,
                                                        const HardStopOptions& stops);

/// State and integrator of one actuator. No allocation, no faults (see
/// FaultInjector); the owner calls it from one thread.
class ActuatorPlant {
 public:
  ActuatorPlant() = default;

  /// Sets parameters, sub-step and initial state. Non-RT.
  void configure(const ActuatorPlantParams& params, double substep_s, double position_rad,
                 double velocity_rad_s) noexcept;

  /// Latches the motor drive: `output` (clamped to the DAC range; NaN -> 0) and
  /// whether the amplifier is alive. A dead amplifier is an open circuit: no
  /// current, so neither drive torque nor back-EMF braking.
  void setDrive(double output, bool powered) noexcept;

  /// Advances one sub-step under the latched drive.
  void step() noexcept;

  /// Winding current now, A (0 when unpowered).
  [[nodiscard]] double currentA() const noexcept;
  [[nodiscard]] double positionRad() const noexcept { return position_rad_; }
  [[nodiscard]] double velocityRadS() const noexcept { return velocity_rad_s_; }
  /// Motor terminal voltage of the latched drive, V.
  [[nodiscard]] double voltageV() const noexcept { return voltage_v_; }
  [[nodiscard]] const ActuatorPlantParams& params() const noexcept { return params_; }

  /// Total linear damping on the joint while powered: b + N^2 kt ke / R, N m s/rad.
  [[nodiscard]] double poweredDampingNmSPerRad() const noexcept;
  /// Joint torque of the drive at standstill, N m: N kt V / R.
  [[nodiscard]] double stallTorqueNm() const noexcept;

 private:
  ActuatorPlantParams params_{};
  double substep_s_ = 1e-4;
  double position_rad_ = 0.0;
  double velocity_rad_s_ = 0.0;
  double voltage_v_ = 0.0;
  bool powered_ = true;
  double drive_torque_nm_ = 0.0;  // N kt V / R while powered
  double damping_nm_s_ = 0.0;     // linear damping of the current drive state
  double inertia_over_h_ = 0.0;   // J / h
  double inv_free_ = 0.0;         // 1 / (J/h + damping), the free-motion denominator
};

}  // namespace skillsynth::hal::mock
