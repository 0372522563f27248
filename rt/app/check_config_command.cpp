#include "check_config_command.hpp"

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "exit_codes.hpp"
#include "skillsynth/can/bus_load_report.hpp"
#include "skillsynth/can/can_config_loader.hpp"
#include "skillsynth/hal/config_error.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"

namespace skillsynth::rt::app {

// --check-config: the description and, when it has one, its CAN set-up with
// each bus's worst-case load; nothing is opened.
int runCheckConfig(const RtArguments& args) {
  nlohmann::json out;
  out["robot_file"] = args.robot;
  try {
    const hal::RobotConfig config = hal::loadRobotConfig(args.robot);
    out["robot"] = config.name;
    out["actuators"] = config.actuators.size();
    out["period_s"] = static_cast<double>(config.period_ns) * 1e-9;
    std::fprintf(stderr, "%s: %s, %zu actuators, %g ms period\n", args.robot.c_str(),
                 config.name.c_str(), config.actuators.size(),
                 static_cast<double>(config.period_ns) * 1e-6);
    out["can"] = nullptr;
    try {
      const can::CanConfig c = can::loadCanConfig(args.robot, config);
      nlohmann::json buses = nlohmann::json::array();
      for (const can::BusLoadReport& r : can::busLoadReports(c, config)) {
        nlohmann::json b;
        b["name"] = r.bus;
        b["interface"] = r.interface;
        b["bitrate_bit_s"] = r.timing.bitrate_bit_s;
        b["data_bitrate_bit_s"] = r.timing.data_bitrate_bit_s;
        b["bits_per_cycle"] = r.load.bits_per_cycle;
        b["time_per_cycle_s"] = r.load.time_per_cycle_s;
        b["load"] = r.load.load;
        nlohmann::json frames = nlohmann::json::array();
        for (const can::FrameLoadEntry& f : r.frames) {
          frames.push_back({{"what", f.what},
                            {"bytes", f.len},
                            {"count", f.count},
                            {"every_cycles", f.every_cycles},
                            {"worst_case_bits", can::classicFrameBits(f.len, f.extended)}});
        }
        b["frames"] = frames;
        buses.push_back(b);
        std::fprintf(stderr, "  %s\n", can::describe(r).c_str());
      }
      out["can"] = {{"profile", c.has_cia402 ? "cia402" : "packed"},
                    {"max_bus_load", c.max_bus_load},
                    {"buses", buses}};
    } catch (const hal::ConfigError& e) {
      if (e.field() != "can" || e.problem().rfind("missing", 0) != 0 || args.hal == "can") {
        throw;
      }
      std::fprintf(stderr, "  no CAN set-up (no can: section)\n");
    }
  } catch (const hal::ConfigError& e) {
    std::fprintf(stderr, "skillsynth-rt: %s\n", e.what());
    out["ok"] = false;
    out["error"] = e.what();
    if (args.json) {
      std::cout << out.dump() << "\n";
    }
    return kExitBadInput;
  }
  out["ok"] = true;
  if (args.json) {
    std::cout << out.dump() << "\n";
  }
  return 0;
}

}  // namespace skillsynth::rt::app
