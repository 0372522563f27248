#pragma once
// The Gifu Hand's description and DAQ layout from config/, and fake boards
// shaped after it, for the DAQ driver's tests.

#include <cstdlib>
#include <filesystem>
#include <string>

#include "skillsynth/drivers/daq/daq_config_loader.hpp"
#include "skillsynth/drivers/daq/fake/fake_layout.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"

namespace skillsynth::drivers::daq::test {

inline std::filesystem::path sourceDir() {
  const char* src = std::getenv("SKILLSYNTH_SOURCE_DIR");
  return src != nullptr ? src : ".";
}

inline hal::RobotConfig gifuRobot() {
  return hal::loadRobotConfig(sourceDir() / "config" / "gifu_hand.yaml");
}

inline DaqConfig gifuDaq(const hal::RobotConfig& robot) {
  return loadDaqConfig(robot);
}

/// Every actuator's counter, A/D and D/A on one board (the benchmark's and
/// the instruction-list tests' single-device layout): counter subdevice 0,
/// AI subdevice 1, AO subdevice 2, DIO subdevice 3 for the watchdog.
inline std::string oneBoardLayout(const hal::RobotConfig& robot, bool watchdog) {
  std::string counters;
  std::string analog;
  for (std::size_t a = 0; a < robot.actuators.size(); ++a) {
    const std::string entry =
        "    - {joint: " + robot.actuators[a].name + ", channel: " + std::to_string(a) + "}\n";
    counters += entry;
    analog += entry;
  }
  std::string text =
      "devices:\n  - {name: board, path: /dev/comedi7}\n"
      "counters:\n  device: board\n  subdevice: 0\n  mode: quadrature_x4\n  channels:\n" +
      counters +
      "adc:\n  device: board\n  subdevice: 1\n  range: 0\n  aref: differential\n  channels:\n" +
      analog +
      "dac:\n  device: board\n  subdevice: 2\n  range: 1\n  aref: ground\n  safe_v: 0.0\n"
      "  channels:\n" +
      analog;
  if (watchdog) {
    text += "watchdog: {device: board, subdevice: 3, channel: 5}\n";
  }
  return text;
}

}  // namespace skillsynth::drivers::daq::test
