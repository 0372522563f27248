#include "skillsynth/hal/mujoco/mujoco_hardware.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "skillsynth/hal/conversions.hpp"

namespace skillsynth::hal::mujoco {

MujocoHardware::MujocoHardware(const RobotConfig& config, MujocoScene& scene,
                               const MujocoOptions& options)
    : scene_(scene), noise_(options.seed) {
  count_ = config.actuators.size();
  if (count_ == 0 || count_ > kMaxJoints) {
    throw std::invalid_argument("MujocoHardware: actuators: need 1.." + std::to_string(kMaxJoints));
  }
  period_ns_ = config.period_ns;
  const double steps = static_cast<double>(period_ns_) * 1e-9 / scene_.timestepS();
  if (!(steps >= 1.0) || std::abs(steps - std::round(steps)) > 1e-6) {
    throw std::invalid_argument("MujocoHardware: period_ns (" + std::to_string(period_ns_) +
                                ") is not a whole number of MuJoCo steps of " +
                                std::to_string(scene_.timestepS()) + " s");
  }
  steps_per_period_ = static_cast<unsigned>(std::lround(steps));
  scene_.reset(options.ball_start_palm_m);
  mjData* d = scene_.data();
  const mock::HardStopOptions no_stops{};
  for (std::size_t i = 0; i < count_; ++i) {
    const ActuatorConfig& act = config.actuators[i];
    qpos_[i] = scene_.qposAddress(act.name);
    dof_[i] = scene_.dofAddress(act.name);
    encoders_[i] = act.encoder;
    adcs_[i] = act.adc;
    adc_noise_a_[i] = act.plant.adc_noise_a;
    const mock::ActuatorPlantParams p = mock::plantParamsFromConfig(config, i, no_stops);
    output_min_[i] = p.output_min;
    output_max_[i] = p.output_max;
    volts_per_output_[i] = p.amplifier_gain_v_per_v;
    torque_per_amp_[i] = p.gear_ratio * p.torque_constant_nm_per_a;
    amps_per_volt_[i] = 1.0 / p.winding_resistance_ohm;
    amps_per_rad_s_[i] = p.back_emf_v_s_per_rad * p.gear_ratio / p.winding_resistance_ohm;
    d->qpos[qpos_[i]] = options.initial_position_rad[i];
  }
  for (const CouplingConfig& c : config.couplings) {
    const auto it = std::find_if(config.actuators.begin(), config.actuators.end(),
                                 [&](const ActuatorConfig& a) { return a.name == c.actuator; });
    if (it == config.actuators.end()) {
      throw std::invalid_argument("MujocoHardware: couplings (" + c.joint +
                                  ").actuator: no actuator named '" + c.actuator + "'");
    }
    const auto followed = static_cast<std::size_t>(it - config.actuators.begin());
    d->qpos[scene_.qposAddress(c.joint)] = c.ratio * options.initial_position_rad[followed];
  }
  mj_forward(scene_.model(), d);
}

void MujocoHardware::latch(const OutputFrame* frame) noexcept {
  for (std::size_t i = 0; i < count_; ++i) {
    const double raw = frame != nullptr ? frame->output[i] : 0.0;
    const double clean = std::isfinite(raw) ? raw : 0.0;
    output_[i] = std::min(std::max(clean, output_min_[i]), output_max_[i]);
  }
}

void MujocoHardware::start() {
  latch(nullptr);
  started_.store(true, std::memory_order_release);
}

void MujocoHardware::stop() noexcept {
  started_.store(false, std::memory_order_release);
  latch(nullptr);
}

HalStatus MujocoHardware::readFromRt(SensorFrame& frame) noexcept {
  if (!started_.load(std::memory_order_acquire)) {
    return HalStatus::kNotStarted;
  }
  const mjData* d = scene_.data();
  frame.stamp_ns = static_cast<std::uint64_t>(sim_time_ns_);
  frame.actuator_count = count_;
  for (std::size_t i = 0; i < count_; ++i) {
    frame.encoder_counts[i] = countsFromJointRad(encoders_[i], d->qpos[qpos_[i]]);
    frame.adc_codes[i] = adcCodeFromCurrent(adcs_[i], current_a_[i] + noise_.next(adc_noise_a_[i]));
    frame.status[i] = isAdcSaturated(adcs_[i], frame.adc_codes[i]) ? ActuatorStatus::kSaturated
                                                                   : ActuatorStatus::kOk;
  }
  return diverged_ ? HalStatus::kDeviceError : HalStatus::kOk;
}

HalStatus MujocoHardware::writeFromRt(const OutputFrame& frame) noexcept {
  if (!started_.load(std::memory_order_acquire)) {
    return HalStatus::kNotStarted;
  }
  const bool valid = frame.actuator_count == count_;
  latch(valid ? &frame : nullptr);
  mjData* d = scene_.data();
  for (unsigned s = 0; s < steps_per_period_; ++s) {
    for (std::size_t i = 0; i < count_; ++i) {
      const double volts = volts_per_output_[i] * output_[i];
      current_a_[i] = amps_per_volt_[i] * volts - amps_per_rad_s_[i] * d->qvel[dof_[i]];
      d->qfrc_applied[dof_[i]] = torque_per_amp_[i] * current_a_[i];
    }
    if (!scene_.step()) {
      diverged_ = true;
    }
  }
  sim_time_ns_ += period_ns_;
  return valid && !diverged_ ? HalStatus::kOk : HalStatus::kDeviceError;
}

double MujocoHardware::truePositionRad(std::size_t actuator) const noexcept {
  return actuator < count_ ? scene_.data()->qpos[qpos_[actuator]] : 0.0;
}

double MujocoHardware::trueCurrentA(std::size_t actuator) const noexcept {
  return actuator < count_ ? current_a_[actuator] : 0.0;
}

double MujocoHardware::appliedOutput(std::size_t actuator) const noexcept {
  return actuator < count_ ? output_[actuator] : 0.0;
}

}  // namespace skillsynth::hal::mujoco
