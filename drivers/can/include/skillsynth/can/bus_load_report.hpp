#pragma once
// The worst-case load of every bus of a robot's CAN set-up, per control
// period: the cyclic frames (SYNC, RPDO1/TPDO1 or the packed frames) and the
// periodic ones (heartbeats) at their rate. Start-up refuses a set-up above
// can.max_bus_load; `skillsynth-rt --check-config` prints these figures.

#include <string>
#include <vector>

#include "skillsynth/can/bus_load.hpp"
#include "skillsynth/can/can_config.hpp"
#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::can {

struct BusLoadReport {
  std::string bus;
  std::string interface;
  BusTiming timing;
  std::vector<FrameLoadEntry> frames;
  BusLoad load;
};

[[nodiscard]] std::vector<BusLoadReport> busLoadReports(const CanConfig& config,
                                                        const hal::RobotConfig& robot);

/// One line per bus: "bus arm_a (can0): 0.358 worst-case load, 716 bits per
/// 2 ms cycle at 1000000 bit/s".
[[nodiscard]] std::string describe(const BusLoadReport& report);

}  // namespace skillsynth::can
