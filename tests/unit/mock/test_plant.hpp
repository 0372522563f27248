#pragma once
// A hand-built plant for the mock tests, independent of the YAML loader, with
// numbers chosen so every analytic figure is easy to check by hand:
//   N = 10, kt = ke = 0.01, R = 10 ohm -> back-EMF damping N^2 kt ke / R = 1e-3 N m s/rad
//   J = 4e-4 + N^2 * 1e-6 = 5e-4 kg m^2, b = 1e-3 -> tau = J / (b + 1e-3) = 0.25 s
//   drive torque at standstill N kt V / R = 0.01 N m per volt, f_c = 2e-3 N m
//   encoder 512 counts/rev on the motor -> 5120 counts per joint revolution

#include <cstddef>
#include <cstdint>
#include <string>

#include "skillsynth/hal/hardware_interface.hpp"
#include "skillsynth/hal/mock/mock_hardware.hpp"
#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::hal::mock::test {

inline ActuatorConfig testActuator(const std::string& name) {
  ActuatorConfig a;
  a.name = name;
  a.encoder.counts_per_rev = 512.0;
  a.encoder.gear_ratio = 10.0;
  a.encoder.counter_bits = 32;
  a.adc.bits = 16;
  a.adc.volts_min = -10.0;
  a.adc.volts_max = 10.0;
  a.adc.amps_per_volt = 0.05;  // +-0.5 A full scale
  a.output.units_per_amp = 10.0;
  a.output.min = -10.0;
  a.output.max = 10.0;
  a.limits.position_min_rad = -1.0;
  a.limits.position_max_rad = 1.0;
  a.plant.torque_constant_nm_per_a = 0.01;
  a.plant.back_emf_v_s_per_rad = 0.01;
  a.plant.winding_resistance_ohm = 10.0;
  a.plant.rotor_inertia_kg_m2 = 1e-6;
  a.plant.link_inertia_kg_m2 = 4e-4;
  a.plant.viscous_nm_s_per_rad = 1e-3;
  a.plant.coulomb_nm = 2e-3;
  a.plant.amplifier_gain_v_per_v = 1.0;
  a.plant.adc_noise_a = 0.0;
  return a;
}

/// `count` identical actuators "a0", "a1", ...; 2 ms period.
inline RobotConfig testConfig(std::size_t count = 1) {
  RobotConfig c;
  c.name = "test";
  c.period_ns = 2'000'000;
  for (std::size_t i = 0; i < count; ++i) {
    c.actuators.push_back(testActuator("a" + std::to_string(i)));
  }
  return c;
}

/// Same config with limits so wide the stops are never reached.
inline RobotConfig freeConfig(std::size_t count = 1) {
  RobotConfig c = testConfig(count);
  for (auto& a : c.actuators) {
    a.limits.position_min_rad = -1e6;
    a.limits.position_max_rad = 1e6;
  }
  return c;
}

/// Output that makes `torque_nm` at standstill on actuator `a` (voltage drive).
inline double outputForStallTorque(const ActuatorConfig& a, double torque_nm) {
  const PlantConfig& p = a.plant;
  return torque_nm * p.winding_resistance_ohm /
         (a.encoder.gear_ratio * p.torque_constant_nm_per_a * p.amplifier_gain_v_per_v);
}

/// Runs `cycles` read/write cycles with the same output on every actuator;
/// returns the last frame read.
inline SensorFrame runCycles(MockHardware& mock, double output, std::size_t cycles) {
  SensorFrame in;
  OutputFrame out;
  out.actuator_count = mock.actuatorCount();
  for (std::size_t i = 0; i < out.actuator_count; ++i) {
    out.output[i] = output;
  }
  for (std::size_t k = 0; k < cycles; ++k) {
    (void)mock.readFromRt(in);
    (void)mock.writeFromRt(out);
  }
  (void)mock.readFromRt(in);
  return in;
}

}  // namespace skillsynth::hal::mock::test
