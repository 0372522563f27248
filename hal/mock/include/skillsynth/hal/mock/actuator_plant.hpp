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
// Integration. The output is a zero-order hold over the period, so while the
// joint slides one way and touches no stop, the plant is the linear ODE
// J qd' = F' - B qd with constant F' = N kt V / R - f_c sign(qd), solved exactly:
//   qd(t + h) = e^(-h B/J) qd(t) + (1 - e^(-h B/J)) / B * F'
//   q(t + h)  = q(t) + P qd(t) + Q F',  P = J (1 - e^(-h B/J)) / B,  Q = (h - P) / B
// with the factors precomputed (no exp() per cycle). No discretisation error on
// the motor/viscous dynamics, however stiff the back-EMF damping.
//  - Whole period at once: when the exact period step keeps the sign of qd
//    (qd is monotone, so no Coulomb event inside) and ends inside the stops,
//    it is the answer. Otherwise the period is cut into `substeps`:
//  - Coulomb friction is set-valued at qd = 0; taken at the end-of-sub-step
//    velocity it is a 1-D complementarity problem with a closed-form answer:
//    stick when the largest friction impulse can bring the joint to rest, else
//    slide with f_c opposing. A joint at rest under |tau| <= f_c stays exactly at
//    rest, no chattering (an explicit scheme, RK2 included, needs a smoothing
//    band or a stick-state machine for that).
//  - In stop contact the stiff spring-damper is taken backward Euler (implicit
//    in velocity and position, q += h qd_new): unconditionally stable for any
//    stop stiffness; accuracy inside a stop does not matter, stability does.
// Remaining error: a stick or reversal, and a stop entry, lands on a sub-step
// boundary (at most period / substeps late); position within such a sub-step
// is a trapezoid.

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

  /// Sets parameters, period, sub-steps per period (>= 1) and initial state. Non-RT.
  void configure(const ActuatorPlantParams& params, double period_s, unsigned substeps,
                 double position_rad, double velocity_rad_s) noexcept;

  /// Latches the motor drive: `output` (clamped to the DAC range; NaN -> 0) and
  /// whether the amplifier is alive. A dead amplifier is an open circuit: no
  /// current, so neither drive torque nor back-EMF braking.
  void setDrive(double output, bool powered) noexcept;

  /// Advances one period under the latched drive: in one exact step when no
  /// Coulomb event or stop contact can happen inside it, else in sub-steps.
  void advancePeriod() noexcept;

  /// Moves the hard stops (a jam: both beside the joint; gone: +-1e9). RT.
  void setStops(double stop_min_rad, double stop_max_rad) noexcept {
    params_.stop_min_rad = stop_min_rad;
    params_.stop_max_rad = stop_max_rad;
  }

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
  // Exact map of the free linear ODE J qd' = F' - B qd over a time h:
  // qd_new = decay qd + gain F',  q_new = q + pos_per_velocity qd + pos_per_force F'.
  struct LinearStep {
    double decay = 1.0;
    double gain_s_per_kg_m2 = 0.0;
    double pos_per_velocity_s = 0.0;
    double pos_per_force_s2_per_kg_m2 = 0.0;
  };
  [[nodiscard]] static LinearStep exactLinearStep(double inertia_kg_m2, double damping_nm_s,
                                                  double h_s) noexcept;
  [[nodiscard]] bool tryExactPeriod() noexcept;
  void substep() noexcept;
  [[nodiscard]] bool insideStops(double position_rad) const noexcept {
    return position_rad <= params_.stop_max_rad && position_rad >= params_.stop_min_rad;
  }

  ActuatorPlantParams params_{};
  double substep_s_ = 1e-4;
  unsigned substeps_ = 1;
  double position_rad_ = 0.0;
  double velocity_rad_s_ = 0.0;
  double voltage_v_ = 0.0;
  bool powered_ = true;
  double drive_torque_nm_ = 0.0;  // N kt V / R while powered
  double inertia_over_h_ = 0.0;   // J / h of a sub-step
  // Reciprocals precomputed so the cycle multiplies instead of dividing.
  double torque_per_volt_ = 0.0;       // N kt / R
  double amps_per_volt_ = 0.0;         // 1 / R
  double amps_per_joint_rad_s_ = 0.0;  // ke N / R
  double contact_inv_powered_ = 0.0;   // 1 / (J/h + B + k h + c), backward Euler in a stop
  double contact_inv_dead_ = 0.0;
  double contact_inv_ = 0.0;  // the one of the latched state
  // Per amplifier state (powered: B = b + N^2 kt ke / R; dead: B = b) ...
  LinearStep powered_substep_{};
  LinearStep powered_period_{};
  LinearStep dead_substep_{};
  LinearStep dead_period_{};
  // ... and the pair of the latched state.
  LinearStep substep_map_{};
  LinearStep period_map_{};
};

}  // namespace skillsynth::hal::mock
