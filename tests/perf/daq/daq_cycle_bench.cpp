// One read+write cycle of the DAQ driver for 16 counters, 16 A/D and 16 D/A
// channels (the Gifu Hand) against the fake backend: what the driver itself
// costs per cycle (list filling, conversions, fault checks) plus the fake's
// interpretation of the lists, without a system call. On a real board each
// list is one ioctl on top of this (see drivers/daq/README.md for the RT VM
// figure against comedi_test).
//
//   OneBoard    every channel on one board: one read list (32 instructions)
//               and one write list (16 D/A + the watchdog)
//   GifuLayout  config/gifu_hand_daq.yaml: three boards, three lists

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "skillsynth/drivers/daq/daq_config_loader.hpp"
#include "skillsynth/drivers/daq/daq_hardware.hpp"
#include "skillsynth/drivers/daq/fake/fake_layout.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"

namespace {

namespace daq = skillsynth::drivers::daq;
namespace hal = skillsynth::hal;

hal::RobotConfig gifuRobot() {
  const char* src = std::getenv("SKILLSYNTH_SOURCE_DIR");
  return hal::loadRobotConfig(std::filesystem::path(src != nullptr ? src : ".") / "config" /
                              "gifu_hand.yaml");
}

std::string oneBoardLayout(const hal::RobotConfig& robot) {
  std::string list;
  for (std::size_t a = 0; a < robot.actuators.size(); ++a) {
    list += "    - {joint: " + robot.actuators[a].name + ", channel: " + std::to_string(a) + "}\n";
  }
  return "devices:\n  - {name: board, path: /dev/comedi7}\n"
         "counters:\n  device: board\n  subdevice: 0\n  mode: quadrature_x4\n  channels:\n" +
         list + "adc:\n  device: board\n  subdevice: 1\n  range: 0\n  aref: differential\n" +
         "  channels:\n" + list +
         "dac:\n  device: board\n  subdevice: 2\n  range: 0\n  aref: ground\n  safe_v: 0.0\n" +
         "  channels:\n" + list + "watchdog: {device: board, subdevice: 3, channel: 0}\n";
}

void runCycles(benchmark::State& state, const hal::RobotConfig& robot,
               const daq::DaqConfig& config) {
  daq::fake::FakeBoardSet boards = daq::fake::fakeBoardsFor(config, robot);
  for (auto& b : boards.boards) {
    b->keepHistory(false);
  }
  daq::DaqHardware hw(robot, config, boards.opener(), daq::DaqHardwareOptions{false});
  hw.start();
  hal::SensorFrame in{};
  hal::OutputFrame out{robot.actuators.size(), {}};
  double v = 0.0;
  for (auto _ : state) {
    v = v > 4.0 ? -4.0 : v + 0.001;  // changing codes, inside the stuck-check threshold
    for (std::size_t a = 0; a < out.actuator_count; ++a) {
      out.output[a] = v;
    }
    benchmark::DoNotOptimize(hw.readFromRt(in));
    benchmark::DoNotOptimize(hw.writeFromRt(out));
    benchmark::ClobberMemory();
  }
  if (hw.safeOutputLatched()) {
    state.SkipWithError("the driver latched a fault during the benchmark");
  }
  hw.stop();
}

void oneBoard(benchmark::State& state) {
  const hal::RobotConfig robot = gifuRobot();
  runCycles(state, robot, daq::loadDaqConfigFromString(oneBoardLayout(robot), "one", robot));
}
BENCHMARK(oneBoard)->Name("DaqCycle/OneBoard/16counters_16ad_16da");

void gifuLayout(benchmark::State& state) {
  const hal::RobotConfig robot = gifuRobot();
  runCycles(state, robot, daq::loadDaqConfig(robot));
}
BENCHMARK(gifuLayout)->Name("DaqCycle/GifuLayout/3boards");

}  // namespace
