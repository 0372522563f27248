#include "skillsynth/hal/mock/actuator_plant.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace skillsynth::hal::mock {
namespace {

[[noreturn]] void badField(const RobotConfig& config, std::size_t index, const char* field,
                           const char* what) {
  std::string where = config.source_file.empty() ? std::string{"robot config"} : config.source_file;
  throw std::invalid_argument(where + ": actuators[" + std::to_string(index) + "] (" +
                              config.actuators[index].name + ")." + field + ": " + what);
}

void requirePositive(const RobotConfig& config, std::size_t index, const char* field, double v) {
  if (!(std::isfinite(v) && v > 0.0)) {
    badField(config, index, field, "must be a finite value > 0");
  }
}

void requireNonNegative(const RobotConfig& config, std::size_t index, const char* field, double v) {
  if (!(std::isfinite(v) && v >= 0.0)) {
    badField(config, index, field, "must be a finite value >= 0");
  }
}

}  // namespace

ActuatorPlantParams plantParamsFromConfig(const RobotConfig& config, std::size_t index,
                                          const HardStopOptions& stops) {
  if (index >= config.actuators.size()) {
    throw std::out_of_range("plantParamsFromConfig: actuator index " + std::to_string(index) +
                            " out of range");
  }
  const ActuatorConfig& act = config.actuators[index];
  const PlantConfig& plant = act.plant;
  requirePositive(config, index, "plant.torque_constant_nm_per_a", plant.torque_constant_nm_per_a);
  requireNonNegative(config, index, "plant.back_emf_v_s_per_rad", plant.back_emf_v_s_per_rad);
  requirePositive(config, index, "plant.winding_resistance_ohm", plant.winding_resistance_ohm);
  requireNonNegative(config, index, "plant.rotor_inertia_kg_m2", plant.rotor_inertia_kg_m2);
  requireNonNegative(config, index, "plant.link_inertia_kg_m2", plant.link_inertia_kg_m2);
  requireNonNegative(config, index, "plant.viscous_nm_s_per_rad", plant.viscous_nm_s_per_rad);
  requireNonNegative(config, index, "plant.coulomb_nm", plant.coulomb_nm);
  requireNonNegative(config, index, "plant.adc_noise_a", plant.adc_noise_a);
  requirePositive(config, index, "encoder.gear_ratio", act.encoder.gear_ratio);
  if (!std::isfinite(plant.amplifier_gain_v_per_v)) {
    badField(config, index, "plant.amplifier_gain_v_per_v", "must be finite");
  }
  if (!(act.output.min <= act.output.max)) {
    badField(config, index, "output.min", "must be <= output.max");
  }

  ActuatorPlantParams p;
  const double n = act.encoder.gear_ratio;
  // Reflected inertia: the rotor turns N times faster, so it weighs N^2 on the
  // joint; a coupled link turning `ratio` times the joint weighs ratio^2.
  double coupled_kg_m2 = 0.0;
  for (const CouplingConfig& c : config.couplings) {
    if (c.actuator == act.name) {
      coupled_kg_m2 += c.ratio * c.ratio * c.link_inertia_kg_m2;
    }
  }
  p.inertia_kg_m2 = plant.link_inertia_kg_m2 + n * n * plant.rotor_inertia_kg_m2 + coupled_kg_m2;
  requirePositive(config, index, "plant (link + N^2 rotor + coupled inertia)", p.inertia_kg_m2);
  p.viscous_nm_s_per_rad = plant.viscous_nm_s_per_rad;
  p.coulomb_nm = plant.coulomb_nm;
  p.torque_constant_nm_per_a = plant.torque_constant_nm_per_a;
  p.back_emf_v_s_per_rad = plant.back_emf_v_s_per_rad;
  p.winding_resistance_ohm = plant.winding_resistance_ohm;
  p.gear_ratio = n;
  p.amplifier_gain_v_per_v = plant.amplifier_gain_v_per_v;
  p.output_min = act.output.min;
  p.output_max = act.output.max;
  p.stop_min_rad = act.limits.position_min_rad - stops.margin_rad;
  p.stop_max_rad = act.limits.position_max_rad + stops.margin_rad;

  // Stiffness from the worst push the drive can give: the stall torque at full
  // output then compresses the stop by `penetration_at_stall_rad`.
  const double full_output = std::max(std::abs(act.output.min), std::abs(act.output.max));
  const double stall_nm = n * p.torque_constant_nm_per_a * std::abs(p.amplifier_gain_v_per_v) *
                          full_output / p.winding_resistance_ohm;
  const double penetration = std::max(stops.penetration_at_stall_rad, 1e-9);
  // A drive that cannot push at all still needs a stop; 1 N m is then the scale.
  p.stop_stiffness_nm_per_rad = (stall_nm > 0.0 ? stall_nm : 1.0) / penetration;
  p.stop_damping_nm_s_per_rad = 2.0 * std::max(stops.damping_ratio, 0.0) *
                                std::sqrt(p.stop_stiffness_nm_per_rad * p.inertia_kg_m2);
  return p;
}

ActuatorPlant::FreeStep ActuatorPlant::exactFreeStep(double inertia_kg_m2, double damping_nm_s,
                                                     double h_s) noexcept {
  FreeStep step;
  const double x = h_s * damping_nm_s / inertia_kg_m2;
  step.decay = std::exp(-x);
  // (1 - e^-x) / B, written with expm1 so that small x loses no digits; B -> 0
  // gives the undamped h / J.
  step.gain_s_per_kg_m2 = damping_nm_s > 0.0 ? -std::expm1(-x) / damping_nm_s : h_s / inertia_kg_m2;
  return step;
}

void ActuatorPlant::configure(const ActuatorPlantParams& params, double substep_s,
                              double position_rad, double velocity_rad_s) noexcept {
  params_ = params;
  substep_s_ = substep_s;
  position_rad_ = position_rad;
  velocity_rad_s_ = velocity_rad_s;
  inertia_over_h_ = params_.inertia_kg_m2 / substep_s_;
  powered_step_ = exactFreeStep(params_.inertia_kg_m2, poweredDampingNmSPerRad(), substep_s_);
  dead_step_ = exactFreeStep(params_.inertia_kg_m2, params_.viscous_nm_s_per_rad, substep_s_);
  setDrive(0.0, true);
}

void ActuatorPlant::setDrive(double output, bool powered) noexcept {
  const double clean = std::isnan(output) ? 0.0 : output;
  // min/max rather than clamp: defined even for a degenerate range.
  const double clamped = std::min(std::max(clean, params_.output_min), params_.output_max);
  voltage_v_ = params_.amplifier_gain_v_per_v * clamped;
  powered_ = powered;
  drive_torque_nm_ = powered_ ? stallTorqueNm() : 0.0;
  damping_nm_s_ = powered_ ? poweredDampingNmSPerRad() : params_.viscous_nm_s_per_rad;
  free_ = powered_ ? powered_step_ : dead_step_;
}

double ActuatorPlant::poweredDampingNmSPerRad() const noexcept {
  const double n = params_.gear_ratio;
  return params_.viscous_nm_s_per_rad + n * n * params_.torque_constant_nm_per_a *
                                            params_.back_emf_v_s_per_rad /
                                            params_.winding_resistance_ohm;
}

double ActuatorPlant::stallTorqueNm() const noexcept {
  return params_.gear_ratio * params_.torque_constant_nm_per_a * voltage_v_ /
         params_.winding_resistance_ohm;
}

double ActuatorPlant::currentA() const noexcept {
  if (!powered_) {
    return 0.0;
  }
  const double motor_rad_s = params_.gear_ratio * velocity_rad_s_;
  return (voltage_v_ - params_.back_emf_v_s_per_rad * motor_rad_s) / params_.winding_resistance_ohm;
}

namespace {

// Coulomb friction as a 1-D complementarity problem. `trial` is the end-of-step
// velocity without friction, `friction_dv` the most the friction can change it
// in one sub-step: if that brings the joint to rest it sticks, else it slides
// with the full friction opposing.
double applyCoulomb(double trial, double friction_dv) noexcept {
  if (std::abs(trial) <= friction_dv) {
    return 0.0;
  }
  return trial - std::copysign(friction_dv, trial);
}

}  // namespace

void ActuatorPlant::step() noexcept {
  const double h = substep_s_;
  const double w0 = velocity_rad_s_;

  double penetration_rad = 0.0;
  if (position_rad_ > params_.stop_max_rad) {
    penetration_rad = position_rad_ - params_.stop_max_rad;
  } else if (position_rad_ < params_.stop_min_rad) {
    penetration_rad = position_rad_ - params_.stop_min_rad;
  }

  if (penetration_rad != 0.0) {
    // Backward Euler with the stop: a * qd_new = rhs - f_c, the spring acting on
    // the end-of-step position q + h qd_new. Contact is decided at the start of
    // the sub-step.
    const double k = params_.stop_stiffness_nm_per_rad;
    const double c = params_.stop_damping_nm_s_per_rad;
    const double a = inertia_over_h_ + damping_nm_s_ + k * h + c;
    const double rhs = inertia_over_h_ * w0 + drive_torque_nm_ - k * penetration_rad;
    const double w1 = applyCoulomb(rhs / a, params_.coulomb_nm / a);
    // A stop pushes, never pulls: if the spring-damper would hold the joint back
    // while it leaves, the joint separates this sub-step (free step below).
    const double stop_force_nm = -(k * (penetration_rad + h * w1) + c * w1);
    const bool pulling = penetration_rad > 0.0 ? stop_force_nm > 0.0 : stop_force_nm < 0.0;
    if (!pulling) {
      velocity_rad_s_ = w1;
      position_rad_ += h * w1;
      return;
    }
  }

  // Free motion: exact step of the linear part, friction at the new velocity.
  const double w1 = applyCoulomb(free_.decay * w0 + free_.gain_s_per_kg_m2 * drive_torque_nm_,
                                 free_.gain_s_per_kg_m2 * params_.coulomb_nm);
  velocity_rad_s_ = w1;
  position_rad_ += 0.5 * h * (w0 + w1);
}

}  // namespace skillsynth::hal::mock
