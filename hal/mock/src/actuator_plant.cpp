#include "skillsynth/hal/mock/actuator_plant.hpp"

#include <algorithm>
#include <cmath>

namespace skillsynth::hal::mock {
namespace {

// Coulomb friction as a 1-D complementarity problem. `trial` is the end-of-step
// velocity without friction, `friction_dv` the most the friction can change it
// in that step: if that brings the joint to rest it sticks, else it slides
// with the full friction opposing.
double applyCoulomb(double trial, double friction_dv) noexcept {
  if (std::abs(trial) <= friction_dv) {
    return 0.0;
  }
  return trial - std::copysign(friction_dv, trial);
}

double signOf(double v) noexcept {
  return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
}

}  // namespace

ActuatorPlant::LinearStep ActuatorPlant::exactLinearStep(double inertia_kg_m2, double damping_nm_s,
                                                         double h_s) noexcept {
  LinearStep step;
  const double x = h_s * damping_nm_s / inertia_kg_m2;
  step.decay = std::exp(-x);
  if (x < 1e-3) {
    // Series in x: the closed forms below cancel badly as B -> 0 (and divide by
    // zero at B = 0, the undamped h / J and h^2 / 2J). Truncation < x^3 / 24.
    step.gain_s_per_kg_m2 = h_s / inertia_kg_m2 * (1.0 - x / 2.0 + x * x / 6.0);
    step.pos_per_velocity_s = h_s * (1.0 - x / 2.0 + x * x / 6.0);
    step.pos_per_force_s2_per_kg_m2 = h_s * h_s / inertia_kg_m2 * (0.5 - x / 6.0 + x * x / 24.0);
  } else {
    step.gain_s_per_kg_m2 = -std::expm1(-x) / damping_nm_s;
    step.pos_per_velocity_s = inertia_kg_m2 * step.gain_s_per_kg_m2;
    step.pos_per_force_s2_per_kg_m2 = (h_s - step.pos_per_velocity_s) / damping_nm_s;
  }
  return step;
}

void ActuatorPlant::configure(const ActuatorPlantParams& params, double period_s, unsigned substeps,
                              double position_rad, double velocity_rad_s) noexcept {
  params_ = params;
  substeps_ = std::max(substeps, 1U);
  substep_s_ = period_s / static_cast<double>(substeps_);
  position_rad_ = position_rad;
  velocity_rad_s_ = velocity_rad_s;
  inertia_over_h_ = params_.inertia_kg_m2 / substep_s_;
  torque_per_volt_ =
      params_.gear_ratio * params_.torque_constant_nm_per_a / params_.winding_resistance_ohm;
  amps_per_volt_ = 1.0 / params_.winding_resistance_ohm;
  amps_per_joint_rad_s_ =
      params_.back_emf_v_s_per_rad * params_.gear_ratio / params_.winding_resistance_ohm;
  const double stop_terms =
      params_.stop_stiffness_nm_per_rad * substep_s_ + params_.stop_damping_nm_s_per_rad;
  contact_inv_powered_ = 1.0 / (inertia_over_h_ + poweredDampingNmSPerRad() + stop_terms);
  contact_inv_dead_ = 1.0 / (inertia_over_h_ + params_.viscous_nm_s_per_rad + stop_terms);
  const double j = params_.inertia_kg_m2;
  powered_substep_ = exactLinearStep(j, poweredDampingNmSPerRad(), substep_s_);
  powered_period_ = exactLinearStep(j, poweredDampingNmSPerRad(), period_s);
  dead_substep_ = exactLinearStep(j, params_.viscous_nm_s_per_rad, substep_s_);
  dead_period_ = exactLinearStep(j, params_.viscous_nm_s_per_rad, period_s);
  setDrive(0.0, true);
}

void ActuatorPlant::setDrive(double output, bool powered) noexcept {
  const double clean = std::isnan(output) ? 0.0 : output;
  // min/max rather than clamp: defined even for a degenerate range.
  const double clamped = std::min(std::max(clean, params_.output_min), params_.output_max);
  voltage_v_ = params_.amplifier_gain_v_per_v * clamped;
  powered_ = powered;
  drive_torque_nm_ = powered_ ? stallTorqueNm() : 0.0;
  substep_map_ = powered_ ? powered_substep_ : dead_substep_;
  period_map_ = powered_ ? powered_period_ : dead_period_;
  contact_inv_ = powered_ ? contact_inv_powered_ : contact_inv_dead_;
}

double ActuatorPlant::poweredDampingNmSPerRad() const noexcept {
  const double n = params_.gear_ratio;
  return params_.viscous_nm_s_per_rad + n * n * params_.torque_constant_nm_per_a *
                                            params_.back_emf_v_s_per_rad /
                                            params_.winding_resistance_ohm;
}

double ActuatorPlant::stallTorqueNm() const noexcept {
  return torque_per_volt_ * voltage_v_;
}

double ActuatorPlant::currentA() const noexcept {
  if (!powered_) {
    return 0.0;
  }
  return amps_per_volt_ * voltage_v_ - amps_per_joint_rad_s_ * velocity_rad_s_;
}

void ActuatorPlant::advancePeriod() noexcept {
  if (tryExactPeriod()) {
    return;
  }
  for (unsigned s = 0; s < substeps_; ++s) {
    substep();
  }
}

bool ActuatorPlant::tryExactPeriod() noexcept {
  if (!insideStops(position_rad_)) {
    return false;
  }
  const double w0 = velocity_rad_s_;
  const double fc = params_.coulomb_nm;
  double direction = signOf(w0);
  if (direction == 0.0) {
    if (std::abs(drive_torque_nm_) <= fc) {
      return true;  // at rest and static friction holds: exactly nothing moves
    }
    direction = signOf(drive_torque_nm_);  // breaks away the way it is pushed
  }
  const double force_nm = drive_torque_nm_ - fc * direction;
  const double w1 = period_map_.decay * w0 + period_map_.gain_s_per_kg_m2 * force_nm;
  // qd is monotone over the period (exponential approach to a constant), so
  // the same sign at both ends means it never stopped or reversed inside.
  if (w1 * direction <= 0.0) {
    return false;
  }
  // q is monotone too: inside the stops at both ends means inside throughout.
  const double q1 = position_rad_ + period_map_.pos_per_velocity_s * w0 +
                    period_map_.pos_per_force_s2_per_kg_m2 * force_nm;
  if (!insideStops(q1)) {
    return false;
  }
  velocity_rad_s_ = w1;
  position_rad_ = q1;
  return true;
}

void ActuatorPlant::substep() noexcept {
  const double h = substep_s_;
  const double w0 = velocity_rad_s_;

  double penetration_rad = 0.0;
  if (position_rad_ > params_.stop_max_rad) {
    penetration_rad = position_rad_ - params_.stop_max_rad;
  } else if (position_rad_ < params_.stop_min_rad) {
    penetration_rad = position_rad_ - params_.stop_min_rad;
  }

  if (penetration_rad != 0.0) {
    // Backward Euler with the stop: (J/h + B + k h + c) qd_new = rhs - f_c, the spring acting on
    // the end-of-step position q + h qd_new. Contact is decided at the start of
    // the sub-step.
    const double k = params_.stop_stiffness_nm_per_rad;
    const double c = params_.stop_damping_nm_s_per_rad;
    const double rhs = inertia_over_h_ * w0 + drive_torque_nm_ - k * penetration_rad;
    const double w1 = applyCoulomb(rhs * contact_inv_, params_.coulomb_nm * contact_inv_);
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

  // Free motion: exact linear step, friction at the end-of-step velocity.
  const LinearStep& m = substep_map_;
  const double w1 = applyCoulomb(m.decay * w0 + m.gain_s_per_kg_m2 * drive_torque_nm_,
                                 m.gain_s_per_kg_m2 * params_.coulomb_nm);
  const double direction = signOf(w1);
  if (params_.coulomb_nm == 0.0 || (direction != 0.0 && direction * w0 >= 0.0)) {
    // Constant force over the whole sub-step (no friction, or slid one way
    // throughout): the exact position.
    position_rad_ +=
        m.pos_per_velocity_s * w0 +
        m.pos_per_force_s2_per_kg_m2 * (drive_torque_nm_ - params_.coulomb_nm * direction);
  } else {
    // Stopped or reversed inside the sub-step: trapezoid.
    position_rad_ += 0.5 * h * (w0 + w1);
  }
  velocity_rad_s_ = w1;
}

}  // namespace skillsynth::hal::mock
