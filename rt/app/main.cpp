// skillsynth-rt: the RT process. Loads a robot description, builds the HAL,
// the controller and the cyclic executive, sets the process up for real time
// (rt_setup.hpp), runs the loop fed by the DDS comms thread (--source dds,
// the default: setpoints, commands, state and status over Cyclone DDS on
// --domain N, until SIGINT/SIGTERM or --duration) or by a built-in reference
// (--source reference) for --duration seconds, and reports timing,
// supervisor state and tracking.
//
// --hal can runs the CAN backend of the description's `can:` section (CiA
// 402 drives or a packed-frame hand) on its SocketCAN interfaces, or with
// --can-sim on in-process virtual buses with the drives emulated on the
// bench plant. --check-config validates the description and its bus set-up
// and prints each bus's worst-case load without touching hardware.
//
// Exit paths: SIGINT and SIGTERM are blocked in every thread before the first
// one is spawned and taken here only (sigtimedwait in the main thread). From
// the moment the HAL has started, a SafeStop guard owns the order of the way
// out, whichever way it is (end of run, signal, exception in start-up, FAULT):
// the RT thread's last cycle writes the safe outputs, the HAL is stopped,
// and only then are the comms thread and DDS torn down.
// --hal mujoco runs the physics bench: the description's actuators in the
// MuJoCo hand with two balls of --mujoco-model (hal/mujoco; the MJCF that
// `skillsynth physics-model` generates from the same description).
// --hal daq runs the Gifu Hand's comedi boards (drivers/daq) laid out in the
// description's `daq:` section: counters, A/D currents, D/A voltages.
//
// Exit status: 0 success; 1 the run failed (RT set-up refused without
// --allow-non-rt, a fault was reached, the HAL did not start, a CAN
// interface does not exist); 2 bad usage or bad input (arguments, robot
// description, a bus above max_bus_load, --security files that fail their
// check, plain DDS beyond loopback without --allow-insecure).
//
// --check-box checks the box itself (box_command.hpp, rt/boxcheck): kernel,
// boot parameters, CPU power management, the service user's limits, the
// configured CAN interfaces and Comedi devices; exit 1 on any FAIL.
//
// This file parses and dispatches; the options are in rt_arguments.hpp, the
// run in run_command.hpp (the HAL of --hal in hal_backend.hpp, the way out in
// safe_stop.hpp, the signals in stop_signals.hpp), the checks in
// check_config_command.hpp and box_command.hpp.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "box_command.hpp"
#include "check_config_command.hpp"
#include "exit_codes.hpp"
#include "rt_arguments.hpp"
#include "run_command.hpp"
#include "stop_signals.hpp"

namespace skillsynth::rt::app {
namespace {

int runMain(int argc, char** argv) {
  RtArguments args;
  CLI::App app{"skillsynth-rt: the real-time PD loop of skillsynth, on a robot or a bench mock"};
  addRtOptions(app, args);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }
  args.duration_given = app.count("--duration") > 0;
  // Asking for a built-in reference without naming a source means that source.
  if (app.count("--reference") > 0 && app.count("--source") == 0) {
    args.source = "reference";
  }
  if (args.check_config && args.check_box) {
    std::fprintf(stderr, "skillsynth-rt: --check-config and --check-box: one at a time\n");
    return kExitBadInput;
  }
  if (args.check_config) {
    return runCheckConfig(args);
  }
  if (args.check_box) {
    BoxCommandOptions box;
    box.robot = args.robot;
    box.hal = args.hal;
    box.hal_given = app.count("--hal") > 0;
    box.cpu = args.cpu;
    box.priority = args.priority;
    box.root = args.box_root;
    box.service_user = args.service_user;
    box.json = args.json;
    return runBoxCheck(box);
  }
  if (args.hal != "can" && (args.can_sim || !args.can_interfaces.empty())) {
    std::fprintf(stderr, "skillsynth-rt: --can-sim and --can-iface need --hal can\n");
    return kExitBadInput;
  }
  if (args.hal != "mock" && args.mock_referenced) {
    std::fprintf(stderr, "skillsynth-rt: --mock-referenced needs --hal mock\n");
    return kExitBadInput;
  }
  blockStopSignals();  // before any thread exists: every thread inherits the mask
  return runController(args);
}

}  // namespace
}  // namespace skillsynth::rt::app

int main(int argc, char** argv) {
  // Whatever escapes, the option table's own set-up included, is said and is
  // exit 1, never std::terminate's abort.
  try {
    return skillsynth::rt::app::runMain(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skillsynth-rt: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "skillsynth-rt: unknown exception\n");
  }
  return skillsynth::rt::app::kExitFailed;
}
