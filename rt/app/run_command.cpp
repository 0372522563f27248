#include "run_command.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "exit_codes.hpp"
#include "hal_backend.hpp"
#include "safe_stop.hpp"
#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/can/can_config_loader.hpp"
#include "skillsynth/drivers/daq/daq_config_loader.hpp"
#include "skillsynth/hal/config_error.hpp"
#include "skillsynth/hal/mock/mock_hardware.hpp"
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
#include "stop_signals.hpp"

namespace skillsynth::rt::app {
namespace {

namespace daq = skillsynth::drivers::daq;

void printSteps(const RtSetupReport& report) {
  for (const RtStepResult& s : report.steps) {
    if (!s.ok) {
      std::fprintf(stderr, "skillsynth-rt: RT set-up step %s refused: %s\n",
                   std::string(toString(s.step)).c_str(), s.detail.c_str());
    }
  }
}

/// A refusal before anything is opened: said as "skillsynth-rt: <what>",
/// exit kExitBadInput.
class BadInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What the run reads before it opens anything, each section only for the
/// backend that needs it, the command line's overrides applied.
struct RunInputs {
  hal::RobotConfig config;
  daq::DaqConfig daq;
  hal::StoredOffsets offsets;
  can::CanConfig can;
};

RunInputs loadInputs(const RtArguments& args) {
  RunInputs in;
  try {
    in.config = hal::loadRobotConfig(args.robot);
    if (args.hal == "daq") {
      in.daq = daq::loadDaqConfig(in.config);
    }
  } catch (const hal::ConfigError& e) {
    throw BadInput(e.what());
  }
  if (!args.offsets_path.empty()) {
    try {
      in.offsets = hal::loadStoredOffsets(args.offsets_path, in.config);
    } catch (const hal::ConfigError& e) {
      throw BadInput(std::string("--offsets: ") + e.what());
    }
  }
  if (args.hal == "can") {
    try {
      in.can = can::loadCanConfig(args.robot, in.config);
    } catch (const hal::ConfigError& e) {
      throw BadInput(e.what());
    }
  }
  if (args.priority >= 0) {
    in.config.rt_priority = args.priority;
  }
  if (args.cpu >= -1) {
    in.config.cpu = args.cpu;
  }
  // The loop must preempt every other thread of the process, wherever they run
  // (with cpu: -1 they share its CPUs).
  if (args.receive_priority > 0 && args.receive_priority >= in.config.rt_priority) {
    throw BadInput("--dds-receive-priority " + std::to_string(args.receive_priority) +
                   ": must be below the loop's SCHED_FIFO priority " +
                   std::to_string(in.config.rt_priority) + " (rt_priority, --priority)");
  }
  return in;
}

ReferenceOptions referenceOptions(const RtArguments& args) {
  // --source reference enables the robot by itself: on the bench mock (and
  // the simulated CAN buses) by default, on real hardware only when the
  // operator says so.
  const bool auto_enable =
      args.hal == "mock" || args.hal == "mujoco" || args.can_sim || args.auto_enable;
  if (args.source == "reference" && !auto_enable) {
    throw BadInput("--source reference on --hal " + args.hal +
                   " enables the robot by itself: pass --auto-enable to allow it");
  }
  ReferenceOptions ref;
  ref.auto_enable = auto_enable;
  ref.kind = args.reference == "sine" ? ReferenceKind::kSine : ReferenceKind::kStep;
  ref.step_rad = args.step_rad;
  ref.amplitude_rad = args.sine_amplitude_rad;
  ref.frequency_hz = args.sine_hz;
  return ref;
}

/// Security before anything is opened: a controller with bad security files
/// never starts, and one without any says so whenever it is reachable.
void checkDdsSecurity(const RtArguments& args) {
  if (!args.security_dir.empty()) {
    try {
      const proto::SecurityFiles f = proto::checkSecurityDir(args.security_dir);
      std::fprintf(stderr, "skillsynth-rt: DDS Security on: %s (grant %s, certificate until %s)\n",
                   f.subject.c_str(), f.grant.c_str(), f.not_after.c_str());
    } catch (const proto::SecurityConfigError& e) {
      throw BadInput(std::string("--security: ") + e.what());
    }
    return;
  }
  const proto::NetworkScope scope = proto::ddsNetworkScope();
  if (!scope.loopback_only && !args.allow_insecure) {
    throw BadInput("not starting without DDS Security beyond loopback (" + scope.why +
                   "): any host on the network could command the robot; pass --security DIR "
                   "(toolchain/security/make-pki), or --allow-insecure to run plain anyway");
  }
  if (!scope.loopback_only) {
    std::fprintf(stderr,
                 "skillsynth-rt: WARNING: DDS without security beyond loopback (%s, "
                 "--allow-insecure): any host on the network can command the robot\n",
                 scope.why.c_str());
  }
}

DdsCommsOptions commsOptions(const RtArguments& args, const hal::RobotConfig& config) {
  DdsCommsOptions o;
  o.domain_id = args.domain;
  o.state_decimation = args.state_decimation;
  o.status_rate_hz = args.status_rate_hz;
  o.security_dir = args.security_dir;
  o.setpoint_take = args.setpoint_take == "comms"    ? SetpointTake::kCommsThread
                    : args.setpoint_take == "thread" ? SetpointTake::kThread
                                                     : SetpointTake::kListener;
  o.setpoint_priority =
      args.setpoint_priority >= 0 ? args.setpoint_priority : std::max(1, config.rt_priority - 10);
  o.receive_priority = args.receive_priority;
  return o;
}

ExecutiveOptions executiveOptions(const RtArguments& args, const hal::RobotConfig& config) {
  ExecutiveOptions o;
  o.mode = args.free_run ? ClockMode::kFreeRun : ClockMode::kRealTime;
  o.period_ns = config.period_ns;
  // The mock plant (and the MuJoCo scene) advances exactly one period per
  // write, whatever the wall clock did: the controller must see the same
  // grid, or wake-up jitter on a loaded machine differentiates into false
  // velocity-limit faults. The CAN drives sample on SYNC, which goes out on
  // the same grid. The DAQ boards are read when the loop wakes, and stamp the
  // frame themselves.
  o.control_time = args.hal == "daq" ? ControlTime::kWake : ControlTime::kDeadline;
  o.status_every_cycles = args.status_every;
  o.rt.priority = config.rt_priority;
  o.rt.cpu = config.cpu;
  o.rt.other_threads_off_rt_cpu = !args.share_rt_cpu;
  o.rt.hold_cpu_dma_latency = !args.no_cpu_dma_latency;
  if (args.no_memory_lock) {
    o.rt.lock_memory = false;
    o.rt.stack_prefault_bytes = 0;
  }
  if (args.free_run) {
    const auto duration_ns = static_cast<std::int64_t>(args.duration_s * 1e9);
    o.max_cycles =
        static_cast<std::uint64_t>((duration_ns + config.period_ns - 1) / config.period_ns);
  }
  return o;
}

/// False (said, and the run ends with kExitFailed) when a step was refused
/// and --allow-non-rt was not given.
bool acceptSetup(const RtSetupReport& report, bool allow_non_rt) {
  if (report.allOk()) {
    return true;
  }
  printSteps(report);
  if (!allow_non_rt) {
    std::fprintf(stderr,
                 "skillsynth-rt: not running without real-time guarantees "
                 "(pass --allow-non-rt for bench work)\n");
    return false;
  }
  return true;
}

void reportReceiveThreads(const DdsComms& comms, int priority) {
  // Said once, on stderr: the run's log shows what the setpoint path ran with.
  if (comms.receiveThreadsError().empty() && comms.receiveThreadsRaised() > 0) {
    std::fprintf(stderr, "skillsynth-rt: %d DDS receive thread(s) at SCHED_FIFO %d\n",
                 comms.receiveThreadsRaised(), priority);
  } else {
    std::fprintf(stderr,
                 "skillsynth-rt: warning: DDS receive threads left SCHED_OTHER (%d raised)%s%s\n",
                 comms.receiveThreadsRaised(), comms.receiveThreadsError().empty() ? "" : ": ",
                 comms.receiveThreadsError().c_str());
  }
}

}  // namespace

int runController(const RtArguments& args) {
  const bool use_dds = args.source == "dds";
  RunInputs in;
  ReferenceOptions ref_options;
  try {
    in = loadInputs(args);
    ref_options = referenceOptions(args);
    if (use_dds && args.free_run) {
      throw BadInput("--free-run needs --source reference");
    }
    if (use_dds) {
      checkDdsSecurity(args);
    }
  } catch (const BadInput& e) {
    std::fprintf(stderr, "skillsynth-rt: %s\n", e.what());
    return kExitBadInput;
  }
  const hal::RobotConfig& config = in.config;
  ControllerOptions controller_options;
  controller_options.interpolation =
      args.interpolation == "linear" ? InterpolationMode::kLinear : InterpolationMode::kHold;

  // Everything the loop touches is allocated here, before the RT thread exists.
  std::unique_ptr<HalBackend> backend;
  std::unique_ptr<Controller> controller;
  auto channels = std::make_unique<ControllerChannels>();
  std::unique_ptr<ReferenceSource> reference;
  std::unique_ptr<DdsComms> comms;
  try {
    backend = std::make_unique<HalBackend>(args, config, in.daq, in.can);
    controller = std::make_unique<Controller>(config, controller_options);
    controller->setStoredOffsets(in.offsets);
    reference = std::make_unique<ReferenceSource>(config, ref_options, *channels);
    if (use_dds) {
      comms = std::make_unique<DdsComms>(*channels, config, commsOptions(args, config));
    }
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "skillsynth-rt: %s: %s\n", args.robot.c_str(), e.what());
    return kExitBadInput;
  } catch (const std::runtime_error& e) {
    // A CAN interface or a MuJoCo model that cannot be opened.
    std::fprintf(stderr, "skillsynth-rt: hal %s: %s\n", args.hal.c_str(), e.what());
    return kExitFailed;
  }
  hal::HardwareInterface& hardware = backend->hardware();
  const ExecutiveOptions exec_options = executiveOptions(args, config);
  auto executive =
      std::make_unique<CyclicExecutive>(*controller, hardware, *channels, exec_options);
  if (args.free_run) {
    executive->setHooks(
        LoopHooks{reference.get(), &ReferenceSource::beforeCycleHook, nullptr, nullptr});
  }

  // Process-wide RT set-up, then the thread's own steps inside the thread.
  // Before any thread exists (the HAL's start, the RT thread, the comms
  // thread and Cyclone's threads all come later): they inherit the main
  // thread's mask, which this takes the RT CPU out of.
  CpuDmaLatencyHold dma_hold;
  RtSetupReport setup = setUpProcess(exec_options.rt, dma_hold);
  if (!acceptSetup(setup, args.allow_non_rt)) {
    return kExitFailed;
  }

  try {
    hardware.start();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skillsynth-rt: hal %s did not start: %s\n", args.hal.c_str(), e.what());
    return kExitFailed;
  }
  // From here every way out passes through the guard first.
  SafeStop safe_stop(*executive, hardware);

  const RtSetupReport thread_setup = executive->start(args.allow_non_rt);
  for (const RtStepResult& s : thread_setup.steps) {
    setup.steps.push_back(s);
  }
  if (!acceptSetup(thread_setup, args.allow_non_rt)) {
    return kExitFailed;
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
        reportReceiveThreads(*comms, args.receive_priority);
      }
    } else if (!args.free_run) {
      reference->start();
    }
  } catch (const proto::SecurityConfigError& e) {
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

  const auto t_end = std::chrono::steady_clock::now() +
                     std::chrono::nanoseconds(static_cast<std::int64_t>(args.duration_s * 1e9));
  const bool until_signal = use_dds && !args.duration_given;
  int stop_signal = 0;
  while (stop_signal == 0) {
    if (executive->waitForEnd(std::chrono::milliseconds(1))) {
      break;
    }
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

  RunReport report;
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
    const DdsCommsCounters c = comms->counters();
    report.setpoints_sent = c.setpoints_received;
    report.setpoints_rejected = c.setpoints_rejected;
  }
  fillFromExecutive(report, *executive, controller->status(), config);
  report.stop_signal = stop_signal;
  report.final_outputs_safe = executive->stats().final_safe_cycle;
  // Only the bench mock can say what its actuators got last; on other
  // backends the report says the final safe cycle was written.
  const hal::mock::MockHardware* mock = backend->mock();
  for (std::size_t i = 0; mock != nullptr && i < mock->actuatorCount(); ++i) {
    report.final_outputs_safe =
        report.final_outputs_safe && mock->appliedOutput(i) == mock->safeOutput(i);
  }

  try {
    if (!args.histogram_path.empty()) {
      writeCyclictestHistogramFile(args.histogram_path, executive->wakeupLatency());
    }
    if (!args.report_path.empty()) {
      skillsynth::base::writeFileAtomically(args.report_path, toJson(report));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skillsynth-rt: %s\n", e.what());
    return kExitFailed;
  }
  printSummary(std::cerr, report);
  if (args.json) {
    std::cout << toJson(report);
  }
  if (report.state == SafetyState::kFault || report.state == SafetyState::kEstop) {
    std::fprintf(stderr, "skillsynth-rt: the run ended in %s (%s)\n",
                 std::string(toString(report.state)).c_str(),
                 std::string(toString(report.fault)).c_str());
    if (const std::string r = backend->canFaultReport(); !r.empty()) {
      std::fprintf(stderr, "skillsynth-rt: hal can: %s\n", r.c_str());
    }
    return kExitFailed;
  }
  return 0;
}

}  // namespace skillsynth::rt::app
