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

#include <signal.h>
#include <time.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "box_command.hpp"
#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/can/bus_load_report.hpp"
#include "skillsynth/can/can_backend.hpp"
#include "skillsynth/can/can_config_loader.hpp"
#include "skillsynth/can/sim/virtual_can_rig.hpp"
#include "skillsynth/drivers/daq/comedi/comedi_device.hpp"
#include "skillsynth/drivers/daq/daq_config_loader.hpp"
#include "skillsynth/drivers/daq/daq_hardware.hpp"
#include "skillsynth/hal/config_error.hpp"
#include "skillsynth/hal/mock/mock_hardware.hpp"
#if SKILLSYNTH_WITH_MUJOCO
#include "skillsynth/hal/mujoco/mujoco_hardware.hpp"
#endif
#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/hal/stored_offsets.hpp"
#include "skillsynth/proto/network_scope.hpp"
#include "skillsynth/proto/security_files.hpp"
#include "skillsynth/rt/comms/dds_comms.hpp"
#include "skillsynth/rt/controller.hpp"
#include "skillsynth/rt/cyclic_executive.hpp"
#include "skillsynth/rt/cyclictest_format.hpp"
#include "skillsynth/rt/reference_source.hpp"
#include "skillsynth/rt/rt_setup.hpp"
#include "skillsynth/rt/run_report.hpp"

namespace {

namespace rt = skillsynth::rt;
namespace hal = skillsynth::hal;
namespace daq = skillsynth::drivers::daq;
namespace can = skillsynth::can;

constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;

// The signals that end a run. Blocked process-wide before any thread exists
// (threads inherit the mask), so none can land in the RT thread or in a DDS
// thread; the main thread takes them synchronously.
sigset_t stopSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

void blockStopSignals() {
  const sigset_t set = stopSignals();
  if (const int err = pthread_sigmask(SIG_BLOCK, &set, nullptr); err != 0) {
    throw std::runtime_error(std::string("pthread_sigmask: ") + std::strerror(err));
  }
}

/// Waits up to `timeout` for SIGINT/SIGTERM; returns the signal or 0.
int waitForStopSignal(std::chrono::milliseconds timeout) {
  const sigset_t set = stopSignals();
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(timeout.count() / 1000);
  ts.tv_nsec = static_cast<long>((timeout.count() % 1000) * 1'000'000);
  const int sig = sigtimedwait(&set, nullptr, &ts);
  return sig > 0 ? sig : 0;
}

/// The way out once the HAL has started: RT loop's final safe cycle (in
/// CyclicExecutive::stop: the RT thread writes the safe outputs before it
/// ends), then the HAL stopped. Runs at most once, from release() or the
/// destructor, so every exit path (return, exception) passes through it
/// before the comms thread and DDS are torn down.
class SafeStop {
 public:
  SafeStop(rt::CyclicExecutive& executive, hal::HardwareInterface& hardware) noexcept
      : executive_(executive), hardware_(hardware) {}
  ~SafeStop() { release(); }
  SafeStop(const SafeStop&) = delete;
  SafeStop& operator=(const SafeStop&) = delete;

  void release() noexcept {
    if (done_) {
      return;
    }
    done_ = true;
    executive_.stop();
    hardware_.stop();
  }

 private:
  rt::CyclicExecutive& executive_;
  hal::HardwareInterface& hardware_;
  bool done_ = false;
};

struct Arguments {
  std::string robot = "config/gifu_hand.yaml";
  std::string hal = "mock";
  std::string mujoco_model = "config/gifu_hand_mujoco.xml";  // --hal mujoco
  std::string source = "dds";                                // dds | reference
  std::uint32_t domain = 0;                                  // DDS domain of --source dds
  unsigned state_decimation = 1;
  double status_rate_hz = 10.0;
  bool duration_given = false;
  std::string reference = "step";
  std::string interpolation = "hold";
  double duration_s = 5.0;
  std::string report_path;
  std::string histogram_path;
  bool allow_non_rt = false;
  bool free_run = false;
  bool json = false;
  bool auto_enable = false;  // --auto-enable: the built-in reference enables by itself
  int priority = -1;         // -1: from the robot description
  int cpu = -2;              // -2: from the robot description
  double step_rad = 0.2;
  double sine_amplitude_rad = 0.2;
  double sine_hz = 0.5;
  std::uint32_t status_every = 10;
  bool check_config = false;
  bool can_sim = false;
  std::vector<std::string> can_interfaces;
  bool mock_referenced = false;  // --mock-referenced: the bench plant needs no homing
  std::string offsets_path;      // --offsets: skillsynth home --save's file
  bool check_box = false;        // --check-box: check the box, run nothing
  std::string box_root = "/";    // --box-root: where /proc, /sys, /etc, /dev are
  std::string service_user;      // --service-user: whose limits --check-box checks
  std::string security_dir;      // --security: this controller's make-pki folder
  bool allow_insecure = false;   // --allow-insecure: plain DDS beyond loopback
  // Ablation switches (docs/latency.md): each undoes one RT set-up step.
  bool share_rt_cpu = false;               // --share-rt-cpu: other threads may run on the RT CPU
  bool no_memory_lock = false;             // --no-memory-lock: no mlockall, no stack prefault
  bool no_cpu_dma_latency = false;         // --no-cpu-dma-latency: C-states left to the kernel
  std::string setpoint_take = "listener";  // --setpoint-take: comms | listener | thread
  int setpoint_priority = -1;              // --setpoint-priority: -1 = rt priority - 10
  int receive_priority = 0;                // --dds-receive-priority: 0 = Cyclone's default
};

// --check-config: the description and, when it has one, its CAN set-up with
// each bus's worst-case load; nothing is opened.
int checkConfig(const Arguments& args) {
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

void printSteps(const rt::RtSetupReport& report) {
  for (const rt::RtStepResult& s : report.steps) {
    if (!s.ok) {
      std::fprintf(stderr, "skillsynth-rt: RT set-up step %s refused: %s\n",
                   std::string(rt::toString(s.step)).c_str(), s.detail.c_str());
    }
  }
}

int run(const Arguments& args) {
  hal::RobotConfig config;
  try {
    config = hal::loadRobotConfig(args.robot);
  } catch (const hal::ConfigError& e) {
    std::fprintf(stderr, "skillsynth-rt: %s\n", e.what());
    return kExitBadInput;
  }
  daq::DaqConfig daq_config;
  if (args.hal == "daq") {
    try {
      daq_config = daq::loadDaqConfig(config);
    } catch (const hal::ConfigError& e) {
      std::fprintf(stderr, "skillsynth-rt: %s\n", e.what());
      return kExitBadInput;
    }
  }
  hal::StoredOffsets stored_offsets;
  if (!args.offsets_path.empty()) {
    try {
      stored_offsets = hal::loadStoredOffsets(args.offsets_path, config);
    } catch (const hal::ConfigError& e) {
      std::fprintf(stderr, "skillsynth-rt: --offsets: %s\n", e.what());
      return kExitBadInput;
    }
  }
  can::CanConfig can_config;
  if (args.hal == "can") {
    try {
      can_config = can::loadCanConfig(args.robot, config);
    } catch (const hal::ConfigError& e) {
      std::fprintf(stderr, "skillsynth-rt: %s\n", e.what());
      return kExitBadInput;
    }
  }
  if (args.priority >= 0) {
    config.rt_priority = args.priority;
  }
  if (args.cpu >= -1) {
    config.cpu = args.cpu;
  }
  // The loop must preempt every other thread of the process, wherever they run
  // (with cpu: -1 they share its CPUs).
  if (args.receive_priority > 0 && args.receive_priority >= config.rt_priority) {
    std::fprintf(stderr,
                 "skillsynth-rt: --dds-receive-priority %d: must be below the loop's SCHED_FIFO "
                 "priority %d (rt_priority, --priority)\n",
                 args.receive_priority, config.rt_priority);
    return kExitBadInput;
  }

  // --source reference enables the robot by itself: on the bench mock (and
  // the simulated CAN buses) by default, on real hardware only when the
  // operator says so.
  const bool auto_enable =
      args.hal == "mock" || args.hal == "mujoco" || args.can_sim || args.auto_enable;
  if (args.source == "reference" && !auto_enable) {
    std::fprintf(stderr,
                 "skillsynth-rt: --source reference on --hal %s enables the robot by itself: "
                 "pass --auto-enable to allow it\n",
                 args.hal.c_str());
    return kExitBadInput;
  }
  rt::ReferenceOptions ref_options;
  ref_options.auto_enable = auto_enable;
  ref_options.kind = args.reference == "sine" ? rt::ReferenceKind::kSine : rt::ReferenceKind::kStep;
  ref_options.step_rad = args.step_rad;
  ref_options.amplitude_rad = args.sine_amplitude_rad;
  ref_options.frequency_hz = args.sine_hz;
  rt::ControllerOptions controller_options;
  controller_options.interpolation = args.interpolation == "linear" ? rt::InterpolationMode::kLinear
                                                                    : rt::InterpolationMode::kHold;

  // Everything the loop touches is allocated here, before the RT thread exists.
  std::unique_ptr<hal::mock::MockHardware> mock;
#if SKILLSYNTH_WITH_MUJOCO
  std::unique_ptr<hal::mujoco::MujocoScene> mujoco_scene;
  std::unique_ptr<hal::mujoco::MujocoHardware> mujoco;
#endif
  std::unique_ptr<can::CanBackend> can_backend;
  std::unique_ptr<can::sim::VirtualCanRig> can_rig;
  std::unique_ptr<daq::DaqHardware> daq_hardware;
  hal::HardwareInterface* hardware = nullptr;
  std::unique_ptr<rt::Controller> controller;
  auto channels = std::make_unique<rt::ControllerChannels>();
  std::unique_ptr<rt::ReferenceSource> reference;
  std::unique_ptr<rt::DdsComms> comms;
  const bool use_dds = args.source == "dds";
  if (use_dds && args.free_run) {
    std::fprintf(stderr, "skillsynth-rt: --free-run needs --source reference\n");
    return kExitBadInput;
  }
  // Security before anything is opened: a controller with bad security files
  // never starts, and one without any says so whenever it is reachable.
  if (use_dds && !args.security_dir.empty()) {
    try {
      const skillsynth::proto::SecurityFiles f =
          skillsynth::proto::checkSecurityDir(args.security_dir);
      std::fprintf(stderr, "skillsynth-rt: DDS Security on: %s (grant %s, certificate until %s)\n",
                   f.subject.c_str(), f.grant.c_str(), f.not_after.c_str());
    } catch (const skillsynth::proto::SecurityConfigError& e) {
      std::fprintf(stderr, "skillsynth-rt: --security: %s\n", e.what());
      return kExitBadInput;
    }
  } else if (use_dds) {
    const skillsynth::proto::NetworkScope scope = skillsynth::proto::ddsNetworkScope();
    if (!scope.loopback_only && !args.allow_insecure) {
      std::fprintf(stderr,
                   "skillsynth-rt: not starting without DDS Security beyond loopback (%s): any "
                   "host on the network could command the robot; pass --security DIR "
                   "(toolchain/security/make-pki), or --allow-insecure to run plain anyway\n",
                   scope.why.c_str());
      return kExitBadInput;
    }
    if (!scope.loopback_only) {
      std::fprintf(stderr,
                   "skillsynth-rt: WARNING: DDS without security beyond loopback (%s, "
                   "--allow-insecure): any host on the network can command the robot\n",
                   scope.why.c_str());
    }
  }
  try {
    if (args.hal == "mock") {
      hal::mock::MockOptions mock_options;
      mock_options.referenced_at_start = args.mock_referenced;
      mock = std::make_unique<hal::mock::MockHardware>(config, mock_options);
      hardware = mock.get();
    } else if (args.hal == "mujoco") {
#if SKILLSYNTH_WITH_MUJOCO
      mujoco_scene = std::make_unique<hal::mujoco::MujocoScene>(
          hal::mujoco::MujocoScene::fromFile(args.mujoco_model));
      mujoco = std::make_unique<hal::mujoco::MujocoHardware>(config, *mujoco_scene,
                                                             hal::mujoco::MujocoOptions{});
      hardware = mujoco.get();
#else
      // The physics bench is a workstation tool; the arm64 cross build leaves it out.
      throw std::runtime_error(
          "this skillsynth-rt was built without MuJoCo (SKILLSYNTH_WITH_MUJOCO=OFF)");
#endif
    } else if (args.hal == "daq") {
      // The Gifu Hand's comedi boards; opened and checked in start().
      daq_hardware = std::make_unique<daq::DaqHardware>(
          config, daq_config,
          [](const daq::DaqDeviceConfig& device) { return daq::openComediDevice(device.path); });
      hardware = daq_hardware.get();
    } else if (args.can_sim) {
      can_rig = std::make_unique<can::sim::VirtualCanRig>(config, can_config);
      hardware = &can_rig->hardware();
    } else {
      can_backend = can::CanBackend::openSocketCan(config, can_config, args.can_interfaces);
      hardware = &can_backend->hardware();
    }
    controller = std::make_unique<rt::Controller>(config, controller_options);
    controller->setStoredOffsets(stored_offsets);
    reference = std::make_unique<rt::ReferenceSource>(config, ref_options, *channels);
    if (use_dds) {
      rt::DdsCommsOptions comms_options;
      comms_options.domain_id = args.domain;
      comms_options.state_decimation = args.state_decimation;
      comms_options.status_rate_hz = args.status_rate_hz;
      comms_options.security_dir = args.security_dir;
      comms_options.setpoint_take = args.setpoint_take == "comms" ? rt::SetpointTake::kCommsThread
                                    : args.setpoint_take == "thread" ? rt::SetpointTake::kThread
                                                                     : rt::SetpointTake::kListener;
      comms_options.setpoint_priority = args.setpoint_priority >= 0
                                            ? args.setpoint_priority
                                            : std::max(1, config.rt_priority - 10);
      comms_options.receive_priority = args.receive_priority;
      comms = std::make_unique<rt::DdsComms>(*channels, config, comms_options);
    }
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "skillsynth-rt: %s: %s\n", args.robot.c_str(), e.what());
    return kExitBadInput;
  } catch (
      const std::runtime_error& e) {  // a CAN interface or a MuJoCo model that cannot be opened
    std::fprintf(stderr, "skillsynth-rt: hal %s: %s\n", args.hal.c_str(), e.what());
    return kExitFailed;
  }
  const auto can_fault_report = [&]() -> std::string {
    if (can_rig) {
      return can_rig->backend().faultReport();
    }
    return can_backend ? can_backend->faultReport() : std::string();
  };

  rt::ExecutiveOptions exec_options;
  exec_options.mode = args.free_run ? rt::ClockMode::kFreeRun : rt::ClockMode::kRealTime;
  exec_options.period_ns = config.period_ns;
  // The mock plant (and the MuJoCo scene) advances exactly one period per write, whatever the wall
  // clock did: the controller must see the same grid, or wake-up jitter on a
  // loaded machine differentiates into false velocity-limit faults. The CAN
  // drives sample on SYNC, which goes out on the same grid. The DAQ boards
  // are read when the loop wakes, and stamp the frame themselves.
  exec_options.control_time =
      args.hal == "daq" ? rt::ControlTime::kWake : rt::ControlTime::kDeadline;
  exec_options.status_every_cycles = args.status_every;
  exec_options.rt.priority = config.rt_priority;
  exec_options.rt.cpu = config.cpu;
  exec_options.rt.other_threads_off_rt_cpu = !args.share_rt_cpu;
  exec_options.rt.hold_cpu_dma_latency = !args.no_cpu_dma_latency;
  if (args.no_memory_lock) {
    exec_options.rt.lock_memory = false;
    exec_options.rt.stack_prefault_bytes = 0;
  }
  const auto duration_ns = static_cast<std::int64_t>(args.duration_s * 1e9);
  if (args.free_run) {
    exec_options.max_cycles =
        static_cast<std::uint64_t>((duration_ns + config.period_ns - 1) / config.period_ns);
  }
  auto executive =
      std::make_unique<rt::CyclicExecutive>(*controller, *hardware, *channels, exec_options);
  if (args.free_run) {
    executive->setHooks(
        rt::LoopHooks{reference.get(), &rt::ReferenceSource::beforeCycleHook, nullptr, nullptr});
  }

  // Process-wide RT set-up, then the thread's own steps inside the thread.
  // Before any thread exists (the HAL's start, the RT thread, the comms
  // thread and Cyclone's threads all come later): they inherit the main
  // thread's mask, which this takes the RT CPU out of.
  rt::CpuDmaLatencyHold dma_hold;
  rt::RtSetupReport setup = rt::setUpProcess(exec_options.rt, dma_hold);
  if (!setup.allOk()) {
    printSteps(setup);
    if (!args.allow_non_rt) {
      std::fprintf(stderr,
                   "skillsynth-rt: not running without real-time guarantees "
                   "(pass --allow-non-rt for bench work)\n");
      return kExitFailed;
    }
  }

  try {
    hardware->start();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skillsynth-rt: hal %s did not start: %s\n", args.hal.c_str(), e.what());
    return kExitFailed;
  }
  // From here every way out passes through the guard first.
  SafeStop safe_stop(*executive, *hardware);

  const rt::RtSetupReport thread_setup = executive->start(args.allow_non_rt);
  for (const rt::RtStepResult& s : thread_setup.steps) {
    setup.steps.push_back(s);
  }
  if (!thread_setup.allOk()) {
    printSteps(thread_setup);
    if (!args.allow_non_rt) {
      std::fprintf(stderr,
                   "skillsynth-rt: not running without real-time guarantees "
                   "(pass --allow-non-rt for bench work)\n");
      return kExitFailed;
    }
  }
  if (!setup.allOk()) {
    std::fprintf(stderr,
                 "skillsynth-rt: warning: running WITHOUT real-time guarantees "
                 "(--allow-non-rt); latency figures are not those of an RT box\n");
  }
  try {
    if (use_dds) {
      comms->start();  // non-RT thread; throws naming the DDS call that failed
      if (args.receive_priority > 0) {
        // Said once, on stderr: the run's log shows what the setpoint path ran with.
        if (comms->receiveThreadsError().empty() && comms->receiveThreadsRaised() > 0) {
          std::fprintf(stderr, "skillsynth-rt: %d DDS receive thread(s) at SCHED_FIFO %d\n",
                       comms->receiveThreadsRaised(), args.receive_priority);
        } else {
          std::fprintf(
              stderr,
              "skillsynth-rt: warning: DDS receive threads left SCHED_OTHER (%d raised)%s%s\n",
              comms->receiveThreadsRaised(), comms->receiveThreadsError().empty() ? "" : ": ",
              comms->receiveThreadsError().c_str());
        }
      }
    } else if (!args.free_run) {
      reference->start();
    }
  } catch (const skillsynth::proto::SecurityConfigError& e) {
    std::fprintf(stderr, "skillsynth-rt: --security: %s\n", e.what());
    safe_stop.release();
    comms->stop();
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skillsynth-rt: %s\n", e.what());
    safe_stop.release();
    if (comms) {
      comms->stop();
    }
    return kExitFailed;
  }

  const auto t_end = std::chrono::steady_clock::now() + std::chrono::nanoseconds(duration_ns);
  int stop_signal = 0;
  while (stop_signal == 0) {
    if (executive->waitForEnd(std::chrono::milliseconds(1))) {
      break;
    }
    const bool until_signal = use_dds && !args.duration_given;
    if (!args.free_run && !until_signal && std::chrono::steady_clock::now() >= t_end) {
      break;
    }
    stop_signal = waitForStopSignal(std::chrono::milliseconds(50));
  }
  // Safe outputs and the HAL stopped before anything else goes away.
  safe_stop.release();
  if (comms) {
    comms->stop();
  }
  reference->stop();
  dma_hold.release();

  rt::RunReport report;
  report.robot = config.name;
  report.robot_file = args.robot;
  report.hal = args.hal;
  report.reference = use_dds ? "dds" : args.reference;
  report.interpolation = args.interpolation;
  report.rt_ok = setup.allOk();
  report.rt_steps = setup.steps;
  report.setpoints_sent = reference->setpointsSent();
  report.setpoints_rejected = reference->setpointsRejected();
  if (comms) {
    const rt::DdsCommsCounters c = comms->counters();
    report.setpoints_sent = c.setpoints_received;
    report.setpoints_rejected = c.setpoints_rejected;
  }
  rt::fillFromExecutive(report, *executive, controller->status(), config);
  report.stop_signal = stop_signal;
  report.final_outputs_safe = executive->stats().final_safe_cycle;
  // Only the bench mock can say what its actuators got last; on other
  // backends the report says the final safe cycle was written.
  for (std::size_t i = 0; mock && i < mock->actuatorCount(); ++i) {
    report.final_outputs_safe =
        report.final_outputs_safe && mock->appliedOutput(i) == mock->safeOutput(i);
  }

  try {
    if (!args.histogram_path.empty()) {
      rt::writeCyclictestHistogramFile(args.histogram_path, executive->wakeupLatency());
    }
    if (!args.report_path.empty()) {
      skillsynth::base::writeFileAtomically(args.report_path, rt::toJson(report));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skillsynth-rt: %s\n", e.what());
    return kExitFailed;
  }
  rt::printSummary(std::cerr, report);
  if (args.json) {
    std::cout << rt::toJson(report);
  }
  if (report.state == rt::SafetyState::kFault || report.state == rt::SafetyState::kEstop) {
    std::fprintf(stderr, "skillsynth-rt: the run ended in %s (%s)\n",
                 std::string(rt::toString(report.state)).c_str(),
                 std::string(rt::toString(report.fault)).c_str());
    if (const std::string r = can_fault_report(); !r.empty()) {
      std::fprintf(stderr, "skillsynth-rt: hal can: %s\n", r.c_str());
    }
    return kExitFailed;
  }
  return 0;
}

int runMain(int argc, char** argv) {
  Arguments args;
  CLI::App app{"skillsynth-rt: the real-time PD loop of skillsynth, on a robot or a bench mock"};
  app.add_option("--robot", args.robot, "robot description (YAML)")->capture_default_str();
  app.add_option("--hal", args.hal,
                 "hardware backend: mock (bench plant), can (the description's can: section) or "
                 "daq (the Gifu Hand's comedi boards, the description's daq: section) or "
                 "mujoco (the physics bench: the hand and two balls of --mujoco-model)")
      ->capture_default_str()
      ->check(CLI::IsMember({"mock", "daq", "can", "mujoco"}));
  app.add_option("--mujoco-model", args.mujoco_model,
                 "--hal mujoco: the MJCF of `skillsynth physics-model` for this description")
      ->capture_default_str();
  app.add_option("--source", args.source,
                 "setpoint source: dds (the comms thread on --domain) or reference (built-in; "
                 "implied by --reference)")
      ->capture_default_str()
      ->check(CLI::IsMember({"dds", "reference"}));
  app.add_option("--domain", args.domain, "DDS domain id of --source dds")->capture_default_str();
  app.add_option("--security", args.security_dir,
                 "--source dds: DDS Security with this controller's folder from "
                 "toolchain/security/make-pki (profile, certificate, key, governance, "
                 "permissions); checked before start, exit 2 naming the file when invalid");
  app.add_flag("--allow-insecure", args.allow_insecure,
               "--source dds: run without --security although CYCLONEDDS_URI does not keep DDS "
               "on loopback (warns; any host on the network can then command the robot)");
  app.add_option("--state-decimation", args.state_decimation,
                 "--source dds: publish every N-th cycle's JointState")
      ->capture_default_str()
      ->check(CLI::Range(1U, 100000U));
  app.add_option("--status-rate", args.status_rate_hz,
                 "--source dds: periodic ControllerStatus rate, Hz (plus on every change)")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 1000.0));
  app.add_option("--reference", args.reference,
                 "built-in setpoint stream at 30 Hz: step (on every joint) or sine")
      ->capture_default_str()
      ->check(CLI::IsMember({"step", "sine"}));
  app.add_option("--interpolation", args.interpolation, "setpoint interpolation: hold or linear")
      ->capture_default_str()
      ->check(CLI::IsMember({"hold", "linear"}));
  app.add_option("--duration", args.duration_s,
                 "run time, s (simulated time with --free-run; --source dds: until SIGINT/SIGTERM "
                 "when not given)")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 1e6));
  app.add_option("--report", args.report_path, "write the run report as JSON to FILE");
  app.add_option("--histogram", args.histogram_path,
                 "write the wake-up latency histogram to FILE (cyclictest -h format)");
  app.add_flag("--allow-non-rt", args.allow_non_rt,
               "run even when an RT set-up step is refused (bench work)");
  app.add_flag("--free-run", args.free_run, "no sleep: simulated time, as fast as the CPU goes");
  app.add_flag("--json", args.json, "print the report JSON on stdout");
  app.add_flag("--auto-enable", args.auto_enable,
               "--source reference: let the built-in reference enable the robot (implied on "
               "--hal mock; required on real hardware)");
  app.add_option("--priority", args.priority,
                 "SCHED_FIFO priority (default: rt_priority of the robot description)")
      ->check(CLI::Range(1, 99));
  app.add_option("--cpu", args.cpu, "CPU of the RT thread, -1 none (default: the description's)")
      ->check(CLI::Range(-1, 1023));
  app.add_option("--step-rad", args.step_rad, "step size of --reference step, rad")
      ->capture_default_str();
  app.add_option("--sine-amplitude-rad", args.sine_amplitude_rad, "sine amplitude, rad")
      ->capture_default_str();
  app.add_option("--sine-hz", args.sine_hz, "sine frequency, Hz")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  app.add_flag("--check-config", args.check_config,
               "validate the robot description and its CAN set-up, print each bus's worst-case "
               "load (--json: as one object), touch no hardware");
  app.add_flag("--check-box", args.check_box,
               "check this box for the controller (PREEMPT_RT, isolcpus/nohz_full/rcu_nocbs of "
               "the RT CPU, governor, SMT, C-states, /dev/cpu_dma_latency, RT limits of the "
               "service user, the description's CAN interfaces and Comedi devices; only those "
               "of --hal when given): one OK/WARN/FAIL line each with the fix (--json: one "
               "object); exit 1 on any FAIL");
  app.add_option("--box-root", args.box_root,
                 "--check-box: read /proc, /sys, /etc and /dev under DIR (a copy of another box)")
      ->capture_default_str();
  app.add_option("--service-user", args.service_user,
                 "--check-box: the user whose limits and device access are checked (default: "
                 "User= of skillsynth-rt.service, else skillsynth)");
  app.add_flag("--mock-referenced", args.mock_referenced,
               "--hal mock: the bench plant's counters read the true angles from the start, so "
               "no joint needs homing (tests and benchmarks that are not about homing; without "
               "it the mock starts unreferenced, like the hand)");
  app.add_option("--offsets", args.offsets_path,
                 "stored reference offsets (skillsynth home --save): the joints with "
                 "homing.method absolute take theirs, checked against their plausibility window");
  app.add_flag("--can-sim", args.can_sim,
               "--hal can: in-process virtual buses with the drives emulated on the bench plant");
  app.add_option("--can-iface", args.can_interfaces,
                 "--hal can: SocketCAN interface per configured bus, in order (default: the "
                 "description's)");
  app.add_option("--setpoint-take", args.setpoint_take,
                 "--source dds: which thread takes setpoints from DDS: listener (Cyclone's "
                 "receive thread, as it delivers), thread (a waitset on a SCHED_FIFO thread of its "
                 "own, --setpoint-priority) or comms (the comms thread's waitset); docs/latency.md")
      ->capture_default_str()
      ->check(CLI::IsMember({"listener", "thread", "comms"}));
  app.add_option("--setpoint-priority", args.setpoint_priority,
                 "--setpoint-take thread: its SCHED_FIFO priority, 0 SCHED_OTHER (default: the RT "
                 "priority - 10; it runs off the RT CPU)")
      ->check(CLI::Range(0, 99));
  app.add_option("--dds-receive-priority", args.receive_priority,
                 "--source dds: SCHED_FIFO priority of Cyclone's receive threads (recv, recvUC), "
                 "which take the setpoints with --setpoint-take listener; 0 leaves them "
                 "SCHED_OTHER (default); they run off the RT CPU; docs/latency.md")
      ->check(CLI::Range(0, 99));
  app.add_flag("--share-rt-cpu", args.share_rt_cpu,
               "ablation: let the comms, DDS, HAL and reference threads run on the RT thread's "
               "CPU too (by default every thread but the RT one is kept off --cpu)");
  app.add_flag("--no-memory-lock", args.no_memory_lock,
               "ablation: no mlockall and no stack prefault (page faults on the RT thread)");
  app.add_flag("--no-cpu-dma-latency", args.no_cpu_dma_latency,
               "ablation: do not hold /dev/cpu_dma_latency at 0 (deep C-states allowed)");
  app.add_option("--status-every", args.status_every, "status snapshot every N cycles")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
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
    return checkConfig(args);
  }
  if (args.check_box) {
    skillsynth::rt::app::BoxCommandOptions box;
    box.robot = args.robot;
    box.hal = args.hal;
    box.hal_given = app.count("--hal") > 0;
    box.cpu = args.cpu;
    box.priority = args.priority;
    box.root = args.box_root;
    box.service_user = args.service_user;
    box.json = args.json;
    return skillsynth::rt::app::runBoxCheck(box);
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
  return run(args);
}

}  // namespace

int main(int argc, char** argv) {
  // Whatever escapes, the option table's own set-up included, is said and is
  // exit 1, never std::terminate's abort.
  try {
    return runMain(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skillsynth-rt: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "skillsynth-rt: unknown exception\n");
  }
  return kExitFailed;
}
