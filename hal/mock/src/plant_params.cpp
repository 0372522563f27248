#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "skillsynth/hal/mock/actuator_plant.hpp"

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

}  // namespace skillsynth::hal::mock
