#pragma once
// Shared set-up of the CAN bench tests: a robot description with its `can:`
// section, the virtual rig, and the loop of skillsynth-rt over it.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "../../support/without_homing.hpp"
#include "../rt_loop/bench_rig.hpp"
#include "skillsynth/can/can_config_loader.hpp"
#include "skillsynth/can/sim/virtual_can_rig.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"

namespace skillsynth::can::bench {

inline std::filesystem::path configPath(const std::string& name) {
  const char* src = std::getenv("SKILLSYNTH_SOURCE_DIR");
  return std::filesystem::path(src != nullptr ? src : ".") / "config" / name;
}

struct CanBench {
  explicit CanBench(const std::string& robot_file,
                    rt::InterpolationMode mode = rt::InterpolationMode::kLinear)
      // The CAN loop, not homing: the emulated drives and hand start at zero.
      : robot(test::withoutHoming(hal::loadRobotConfig(configPath(robot_file)))),
        config(loadCanConfig(configPath(robot_file), robot)),
        rig(std::make_unique<sim::VirtualCanRig>(robot, config)),
        loop(std::make_unique<rt::bench::BenchRig>(mode, robot, rig->hardware())) {}

  /// Index of an actuator by name.
  [[nodiscard]] std::size_t actuator(const std::string& name) const {
    for (std::size_t i = 0; i < robot.actuators.size(); ++i) {
      if (robot.actuators[i].name == name) {
        return i;
      }
    }
    ADD_FAILURE() << "no actuator " << name;
    return 0;
  }

  /// Enables at the current pose and holds it until the enable ramp is over.
  void enableHere() {
    hal::JointVector q{};
    for (std::size_t i = 0; i < robot.actuators.size(); ++i) {
      q[i] = rig->plant().truePositionRad(i);
    }
    loop->enableAt(q, 1.5);
  }

  /// Cycles until the supervisor leaves ENABLED, at most `limit`; returns
  /// how many cycles that took (limit + 1 when it never did).
  int cyclesToFault(int limit) {
    for (int k = 1; k <= limit; ++k) {
      if (loop->cycle().state == rt::SafetyState::kFault) {
        return k;
      }
    }
    return limit + 1;
  }

  hal::RobotConfig robot;
  CanConfig config;
  std::unique_ptr<sim::VirtualCanRig> rig;
  std::unique_ptr<rt::bench::BenchRig> loop;
};

}  // namespace skillsynth::can::bench
