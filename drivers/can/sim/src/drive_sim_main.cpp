// skillsynth-drive-sim: CiA 402 drives (or a packed-frame hand) emulated on
// the bench plant, on SocketCAN interfaces, for skillsynth-rt --hal can to
// drive: `skillsynth-drive-sim --bus vcan0 --robot config/ur5.yaml`.
//
// Exit status: 0 ran until --duration or SIGINT/SIGTERM; 1 an interface could
// not be opened; 2 bad usage or robot description.

#include <poll.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "skillsynth/can/can_config_loader.hpp"
#include "skillsynth/can/cia402.hpp"
#include "skillsynth/can/sim/drive_emulator.hpp"
#include "skillsynth/can/sim/fault_schedule.hpp"
#include "skillsynth/can/sim/packed_hand_emulator.hpp"
#include "skillsynth/can/socketcan/socketcan_bus.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"

namespace {

namespace can = skillsynth::can;
namespace hal = skillsynth::hal;
using can::sim::FaultKind;

constexpr int kExitOpenFailed = 1;
constexpr int kExitBadUsage = 2;

/// Said as "skillsynth-drive-sim: <what>", exit kExitBadUsage.
class BadUsage : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::atomic<bool> g_stop{false};
extern "C" void onSignal(int /*signal*/) {
  g_stop.store(true);
}

std::int64_t monotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

struct DriveSimArguments {
  std::string robot_path = "config/ur5.yaml";
  std::vector<std::string> interfaces;
  double duration_s = 0.0;  ///< 0: until SIGINT/SIGTERM
  std::vector<std::string> drop_tpdo, emcy, bus_off;
  bool json = false;
};

void addOptions(CLI::App& app, DriveSimArguments& a) {
  app.add_option("--robot", a.robot_path, "robot description with a can: section")
      ->capture_default_str();
  app.add_option("--bus", a.interfaces,
                 "SocketCAN interface per configured bus, in order (default: the description's)");
  app.add_option("--duration", a.duration_s, "run time, s (default: until SIGINT/SIGTERM)")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--drop-tpdo", a.drop_tpdo,
                 "ACTUATOR@S: that drive stops sending TPDO1 at S seconds");
  app.add_option("--emcy", a.emcy, "ACTUATOR@S: that drive sends EMCY 1000h and faults at S");
  app.add_option("--bus-off", a.bus_off, "BUS@S: the drives on that bus fall silent at S");
  app.add_flag("--json", a.json, "print counters and final drive states as one JSON object");
}

/// What the run needs from the description and the command line, checked
/// before any interface is opened.
struct DriveSimPlan {
  hal::RobotConfig robot;
  can::CanConfig config;
  std::vector<std::string> interfaces;  ///< one per config.buses entry
  can::sim::FaultSchedule faults;
};

DriveSimPlan planRun(const DriveSimArguments& a) {
  DriveSimPlan plan;
  try {
    plan.robot = hal::loadRobotConfig(a.robot_path);
    plan.config = can::loadCanConfig(a.robot_path, plan.robot);
  } catch (const hal::ConfigError& e) {
    throw BadUsage(e.what());
  }
  const std::vector<can::CanBusConfig>& buses = plan.config.buses;
  if (!a.interfaces.empty() && a.interfaces.size() != buses.size()) {
    throw BadUsage("--bus: " + std::to_string(a.interfaces.size()) + " interfaces for the " +
                   std::to_string(buses.size()) + " buses of " + a.robot_path);
  }
  for (std::size_t b = 0; b < buses.size(); ++b) {
    plan.interfaces.push_back(a.interfaces.empty() ? buses[b].interface : a.interfaces[b]);
  }
  for (const auto& [kind, texts] :
       {std::pair{FaultKind::kDropTpdo, &a.drop_tpdo}, std::pair{FaultKind::kEmergency, &a.emcy},
        std::pair{FaultKind::kBusOff, &a.bus_off}}) {
    for (const std::string& text : *texts) {
      try {
        plan.faults.add(can::sim::parseScheduledFault(kind, text, plan.robot, plan.config));
      } catch (const std::invalid_argument& e) {
        throw BadUsage(e.what());
      }
    }
  }
  return plan;
}

/// The emulated side of the buses: CiA 402 drives, or the packed-frame hand.
class EmulatedRobot {
 public:
  EmulatedRobot(const DriveSimPlan& plan, const std::vector<can::CanBus*>& buses) {
    if (plan.config.has_cia402) {
      drives_ = std::make_unique<can::sim::DriveEmulator>(plan.robot, plan.config, buses);
      // The tool's clock is CLOCK_MONOTONIC: a controller that stops sending
      // SYNC must still see its heartbeat consumers expire.
      drives_->setSyncClock(false);
    } else {
      hand_ = std::make_unique<can::sim::PackedHandEmulator>(plan.robot, plan.config,
                                                             *buses[plan.config.packed.bus_index]);
    }
  }

  void step(std::int64_t elapsed_ns) {
    if (drives_) {
      drives_->poll();
      drives_->advanceTime(elapsed_ns);
    } else {
      hand_->poll();
    }
  }

  /// Drive faults only reach here for a CiA 402 description (parseScheduledFault).
  void inject(const can::sim::ScheduledFault& f) {
    switch (f.kind) {
      case FaultKind::kBusOff:
        if (drives_) {
          drives_->injectBusOff(f.index);
        } else {
          hand_->injectBusOff({});
        }
        break;
      case FaultKind::kEmergency:
        drives_->injectEmergency(f.index, can::cia402::kErrorGeneric);
        break;
      case FaultKind::kDropTpdo:
        drives_->dropTpdos(f.index, true);
        break;
    }
  }

  [[nodiscard]] nlohmann::json summary(const hal::RobotConfig& robot) const {
    nlohmann::json out;
    if (!drives_) {
      out["cycles"] = hand_->cycles();
      return out;
    }
    const can::sim::EmulatorCounters& c = drives_->counters();
    out["syncs"] = c.syncs;
    out["tpdos_sent"] = c.tpdos_sent;
    out["rpdos_taken"] = c.rpdos_taken;
    out["sdo_answers"] = c.sdo_answers;
    out["sdo_aborts"] = c.sdo_aborts;
    out["emcys_sent"] = c.emcys_sent;
    out["heartbeat_losses"] = c.heartbeat_losses;
    nlohmann::json states = nlohmann::json::object();
    for (std::size_t i = 0; i < robot.actuators.size(); ++i) {
      states[robot.actuators[i].name] = std::string(can::cia402::toString(drives_->driveState(i)));
    }
    out["drive_states"] = states;
    return out;
  }

 private:
  std::unique_ptr<can::sim::DriveEmulator> drives_;
  std::unique_ptr<can::sim::PackedHandEmulator> hand_;
};

/// Serves the buses until --duration or a stop signal; returns the seconds run.
double serve(const std::vector<std::unique_ptr<can::SocketCanBus>>& buses, EmulatedRobot& robot,
             can::sim::FaultSchedule& faults, double duration_s) {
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
    faults.fireDue(t_s, [&](const can::sim::ScheduledFault& f) {
      std::fprintf(stderr, "skillsynth-drive-sim: t=%.3f s: %s %s\n", t_s,
                   std::string(can::sim::optionName(f.kind)).c_str(), f.target.c_str());
      robot.inject(f);
    });
    robot.step(now - last);
    last = now;
  }
  return static_cast<double>(monotonicNs() - t0) * 1e-9;
}

int runSim(int argc, char** argv) {
  DriveSimArguments args;
  CLI::App app{
      "skillsynth-drive-sim: CiA 402 drives (or a packed-frame hand) of a robot description, "
      "emulated on the bench plant, on SocketCAN interfaces"};
  addOptions(app, args);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadUsage;
  }
  DriveSimPlan plan;
  try {
    plan = planRun(args);
  } catch (const BadUsage& e) {
    std::fprintf(stderr, "skillsynth-drive-sim: %s\n", e.what());
    return kExitBadUsage;
  }

  std::vector<std::unique_ptr<can::SocketCanBus>> buses;
  std::vector<can::CanBus*> endpoints;
  try {
    for (const std::string& interface : plan.interfaces) {
      buses.push_back(std::make_unique<can::SocketCanBus>(interface, can::CanBusOptions{}));
      endpoints.push_back(buses.back().get());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skillsynth-drive-sim: %s\n", e.what());
    return kExitOpenFailed;
  }
  EmulatedRobot robot(plan, endpoints);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::fprintf(stderr, "skillsynth-drive-sim: %s: %zu %s on", plan.robot.name.c_str(),
               plan.robot.actuators.size(),
               plan.config.has_cia402 ? "CiA 402 drives" : "packed joints");
  for (const auto& b : buses) {
    std::fprintf(stderr, " %s", b->name().c_str());
  }
  std::fprintf(stderr, "\n");

  const double ran_s = serve(buses, robot, plan.faults, args.duration_s);
  nlohmann::json out = robot.summary(plan.robot);
  out["robot"] = plan.robot.name;
  out["duration_s"] = ran_s;
  if (args.json) {
    std::cout << out.dump() << "\n";
  } else {
    std::fprintf(stderr, "skillsynth-drive-sim: %s\n", out.dump().c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return runSim(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skillsynth-drive-sim: %s\n", e.what());
    return 1;
  }
}
