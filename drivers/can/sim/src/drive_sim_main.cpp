// skillsynth-drive-sim: CiA 402 drives (or a packed-frame hand) emulated on
// the bench plant, on SocketCAN interfaces, for skillsynth-rt --hal can to
// drive: `skillsynth-drive-sim --bus vcan0 --robot config/ur5.yaml`.
//
// Exit status: 0 ran until --duration or SIGINT/SIGTERM; 1 an interface could
// not be opened; 2 bad usage or robot description.

#include <poll.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "skillsynth/can/can_config_loader.hpp"
#include "skillsynth/can/cia402.hpp"
#include "skillsynth/can/sim/drive_emulator.hpp"
#include "skillsynth/can/sim/packed_hand_emulator.hpp"
#include "skillsynth/can/socketcan/socketcan_bus.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"

namespace {

namespace can = skillsynth::can;
namespace hal = skillsynth::hal;

std::atomic<bool> g_stop{false};
extern "C" void onSignal(int /*signal*/) {
  g_stop.store(true);
}

std::int64_t monotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// NAME@SECONDS, NAME an actuator (or a bus for --bus-off).
struct Injection {
  std::string kind;
  std::string target;
  double at_s = 0.0;
  bool done = false;
};

bool parseInjection(const std::string& kind, const std::string& text, Injection& out) {
  const std::size_t at = text.find('@');
  if (at == std::string::npos || at == 0) {
    return false;
  }
  out.kind = kind;
  out.target = text.substr(0, at);
  try {
    std::size_t used = 0;
    out.at_s = std::stod(text.substr(at + 1), &used);
    return used == text.size() - at - 1 && out.at_s >= 0.0;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

static int runSim(int argc, char** argv) {
  std::string robot_path = "config/ur5.yaml";
  std::vector<std::string> interfaces;
  double duration_s = 0.0;
  std::vector<std::string> drop, emcy, bus_off;
  bool json = false;
  CLI::App app{
      "skillsynth-drive-sim: CiA 402 drives (or a packed-frame hand) of a robot description, "
      "emulated on the bench plant, on SocketCAN interfaces"};
  app.add_option("--robot", robot_path, "robot description with a can: section")
      ->capture_default_str();
  app.add_option("--bus", interfaces,
                 "SocketCAN interface per configured bus, in order (default: the description's)");
  app.add_option("--duration", duration_s, "run time, s (default: until SIGINT/SIGTERM)")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--drop-tpdo", drop, "ACTUATOR@S: that drive stops sending TPDO1 at S seconds");
  app.add_option("--emcy", emcy, "ACTUATOR@S: that drive sends EMCY 1000h and faults at S");
  app.add_option("--bus-off", bus_off, "BUS@S: the drives on that bus fall silent at S");
  app.add_flag("--json", json, "print counters and final drive states as one JSON object");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }

  hal::RobotConfig robot;
  can::CanConfig config;
  try {
    robot = hal::loadRobotConfig(robot_path);
    config = can::loadCanConfig(robot_path, robot);
  } catch (const hal::ConfigError& e) {
    std::fprintf(stderr, "skillsynth-drive-sim: %s\n", e.what());
    return 2;
  }
  if (!interfaces.empty() && interfaces.size() != config.buses.size()) {
    std::fprintf(stderr, "skillsynth-drive-sim: --bus: %zu interfaces for the %zu buses of %s\n",
                 interfaces.size(), config.buses.size(), robot_path.c_str());
    return 2;
  }
  std::vector<Injection> injections;
  for (const auto& [kind, list] :
       {std::pair{"drop-tpdo", &drop}, std::pair{"emcy", &emcy}, std::pair{"bus-off", &bus_off}}) {
    for (const std::string& text : *list) {
      Injection inj;
      if (!parseInjection(kind, text, inj)) {
        std::fprintf(stderr, "skillsynth-drive-sim: --%s %s: expected NAME@SECONDS\n", kind,
                     text.c_str());
        return 2;
      }
      injections.push_back(inj);
    }
  }
  const auto actuator_index = [&](const std::string& name) -> int {
    for (std::size_t i = 0; i < robot.actuators.size(); ++i) {
      if (robot.actuators[i].name == name) {
        return static_cast<int>(i);
      }
    }
    return -1;
  };
  const auto bus_index = [&](const std::string& name) -> int {
    for (std::size_t i = 0; i < config.buses.size(); ++i) {
      if (config.buses[i].name == name) {
        return static_cast<int>(i);
      }
    }
    return -1;
  };
  for (const Injection& inj : injections) {
    const bool ok = inj.kind == "bus-off" ? bus_index(inj.target) >= 0
                                          : config.has_cia402 && actuator_index(inj.target) >= 0;
    if (!ok) {
      std::fprintf(stderr, "skillsynth-drive-sim: --%s %s: no such %s\n", inj.kind.c_str(),
                   inj.target.c_str(), inj.kind == "bus-off" ? "bus" : "CiA 402 actuator");
      return 2;
    }
  }

  std::vector<std::unique_ptr<can::SocketCanBus>> buses;
  std::vector<can::CanBus*> raw;
  try {
    for (std::size_t b = 0; b < config.buses.size(); ++b) {
      buses.push_back(std::make_unique<can::SocketCanBus>(
          interfaces.empty() ? config.buses[b].interface : interfaces[b], can::CanBusOptions{}));
      raw.push_back(buses.back().get());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skillsynth-drive-sim: %s\n", e.what());
    return 1;
  }
  std::unique_ptr<can::sim::DriveEmulator> drives;
  std::unique_ptr<can::sim::PackedHandEmulator> hand;
  if (config.has_cia402) {
    drives = std::make_unique<can::sim::DriveEmulator>(robot, config, raw);
    drives->setSyncClock(false);
  } else {
    hand = std::make_unique<can::sim::PackedHandEmulator>(robot, config,
                                                          *raw[config.packed.bus_index]);
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::fprintf(stderr, "skillsynth-drive-sim: %s: %zu %s on", robot.name.c_str(),
               robot.actuators.size(), config.has_cia402 ? "CiA 402 drives" : "packed joints");
  for (const auto& b : buses) {
    std::fprintf(stderr, " %s", b->name().c_str());
  }
  std::fprintf(stderr, "\n");

  std::vector<pollfd> fds;
  fds.reserve(buses.size());
  for (const auto& b : buses) {
    fds.push_back(pollfd{b->fd(), POLLIN, 0});
  }
  const std::int64_t t0 = monotonicNs();
  std::int64_t last = t0;
  while (!g_stop.load()) {
    (void)::poll(fds.data(), fds.size(), 1);
    const std::int64_t now = monotonicNs();
    const double t_s = static_cast<double>(now - t0) * 1e-9;
    if (duration_s > 0.0 && t_s >= duration_s) {
      break;
    }
    for (Injection& inj : injections) {
      if (inj.done || t_s < inj.at_s) {
        continue;
      }
      inj.done = true;
      std::fprintf(stderr, "skillsynth-drive-sim: t=%.3f s: %s %s\n", t_s, inj.kind.c_str(),
                   inj.target.c_str());
      if (inj.kind == "bus-off") {
        if (drives) {
          drives->injectBusOff(static_cast<std::size_t>(bus_index(inj.target)));
        } else {
          hand->injectBusOff({});
        }
      } else if (inj.kind == "emcy") {
        drives->injectEmergency(static_cast<std::size_t>(actuator_index(inj.target)),
                                can::cia402::kErrorGeneric);
      } else {
        drives->dropTpdos(static_cast<std::size_t>(actuator_index(inj.target)), true);
      }
    }
    if (drives) {
      drives->poll();
      drives->advanceTime(now - last);
    } else {
      hand->poll();
    }
    last = now;
  }

  nlohmann::json out;
  out["robot"] = robot.name;
  out["duration_s"] = static_cast<double>(monotonicNs() - t0) * 1e-9;
  if (drives) {
    const can::sim::EmulatorCounters& c = drives->counters();
    out["syncs"] = c.syncs;
    out["tpdos_sent"] = c.tpdos_sent;
    out["rpdos_taken"] = c.rpdos_taken;
    out["sdo_answers"] = c.sdo_answers;
    out["sdo_aborts"] = c.sdo_aborts;
    out["emcys_sent"] = c.emcys_sent;
    out["heartbeat_losses"] = c.heartbeat_losses;
    nlohmann::json states = nlohmann::json::object();
    for (std::size_t i = 0; i < robot.actuators.size(); ++i) {
      states[robot.actuators[i].name] = std::string(can::cia402::toString(drives->driveState(i)));
    }
    out["drive_states"] = states;
  } else {
    out["cycles"] = hand->cycles();
  }
  if (json) {
    std::cout << out.dump() << "\n";
  } else {
    std::fprintf(stderr, "skillsynth-drive-sim: %s\n", out.dump().c_str());
  }
  return 0;
}

int main(int argc, char** argv) {
  try {
    return runSim(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skillsynth-drive-sim: %s\n", e.what());
    return 1;
  }
}
