#pragma once
// For tests that are not about homing on a backend that cannot vouch for its
// counters (the fake DAQ boards, the emulated CAN hand): the description with
// every joint trusting its counter at start (homing.method none), as before
// homing existed. rt_homing_test homes the mock; the bench mock itself has
// MockOptions::referenced_at_start instead.

#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::test {

[[nodiscard]] inline hal::RobotConfig withoutHoming(hal::RobotConfig config) {
  for (hal::ActuatorConfig& a : config.actuators) {
    a.homing.method = hal::HomingMethod::kNone;
  }
  config.homing_sequence.clear();
  return config;
}

}  // namespace skillsynth::test
