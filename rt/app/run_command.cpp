#include "run_command.hpp"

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
#include "run_inputs.hpp"
#include "safe_stop.hpp"
#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/hal/mock/mock_hardware.hpp"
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

void printSteps(const RtSetupReport& report) {
  for (const RtStepResult& s : report.steps) {
    if (!s.ok) {
      std::fprintf(stderr, "skillsynth-rt: RT set-up step %s refused: %s\n",
                   std::string(toString(s.step)).c_str(), s.detail.c_str());
    }
  }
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

/// Everything the loop touches, allocated before the RT thread exists.
struct RunObjects {
  std::unique_ptr<HalBackend> backend;
  std::unique_ptr<Controller> controller;
  std::unique_ptr<ControllerChannels> channels;
  std::unique_ptr<ReferenceSource> reference;
  std::unique_ptr<DdsComms> comms;  ///< --source dds only
  std::unique_ptr<CyclicExecutive> executive;
};

/// A failure while building the run, said as "skillsynth-rt: <what>".
class BuildFailed : public std::runtime_error {
 public:
  BuildFailed(int exit_code, const std::string& what)
      : std::runtime_error(what), exit_code_(exit_code) {}
  [[nodiscard]] int exitCode() const noexcept { return exit_code_; }

 private:
  int exit_code_;
};

RunObjects buildRun(const RtArguments& args, const RunInputs& in,
                    const ReferenceOptions& ref_options, const ExecutiveOptions& exec_options) {
  ControllerOptions controller_options;
  controller_options.interpolation =
      args.interpolation == "linear" ? InterpolationMode::kLinear : InterpolationMode::kHold;
  RunObjects run;
  run.channels = std::make_unique<ControllerChannels>();
  try {
    run.backend = std::make_unique<HalBackend>(args, in.config, in.daq, in.can);
    run.controller = std::make_unique<Controller>(in.config, controller_options);
    run.controller->setStoredOffsets(in.offsets);
    run.reference = std::make_unique<ReferenceSource>(in.config, ref_options, *run.channels);
    if (args.source == "dds") {
      run.comms =
          std::make_unique<DdsComms>(*run.channels, in.config, commsOptions(args, in.config));
    }
  } catch (const std::invalid_argument& e) {
    throw BuildFailed(kExitBadInput, args.robot + ": " + e.what());
  } catch (const std::runtime_error& e) {
    // A CAN interface or a MuJoCo model that cannot be opened.
    throw BuildFailed(kExitFailed, "hal " + args.hal + ": " + e.what());
  }
  run.executive = std::make_unique<CyclicExecutive>(*run.controller, run.backend->hardware(),
                                                    *run.channels, exec_options);
  if (args.free_run) {
    run.executive->setHooks(
        LoopHooks{run.reference.get(), &ReferenceSource::beforeCycleHook, nullptr, nullptr});
  }
  return run;
}

/// The setpoint source once the loop runs: DDS, or the built-in reference's
/// thread (none in --free-run: the loop's hook feeds it). Returns 0, or the
/// exit status after the way out (safe outputs first, then the comms).
int startSource(const RtArguments& args, RunObjects& run, SafeStop& safe_stop) {
  try {
    if (run.comms) {
      run.comms->start();  // non-RT thread; throws naming the DDS call that failed
      if (args.receive_priority > 0) {
        reportReceiveThreads(*run.comms, args.receive_priority);
      }
    } else if (!args.free_run) {
      run.reference->start();
    }
    return 0;
  } catch (const proto::SecurityConfigError& e) {
    std::fprintf(stderr, "skillsynth-rt: --security: %s\n", e.what());
    safe_stop.release();
    run.comms->stop();
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skillsynth-rt: %s\n", e.what());
    safe_stop.release();
    if (run.comms) {
      run.comms->stop();
    }
    return kExitFailed;
  }
}

/// Until the loop ends by itself (--free-run's cycles, a FAULT), --duration
/// passes (not with DDS unless it was given) or a stop signal comes; returns
/// the signal, 0 for none.
int waitForRunEnd(const RtArguments& args, CyclicExecutive& executive) {
  const auto t_end = std::chrono::steady_clock::now() +
                     std::chrono::nanoseconds(static_cast<std::int64_t>(args.duration_s * 1e9));
  const bool until_signal = args.source == "dds" && !args.duration_given;
  int stop_signal = 0;
  while (stop_signal == 0) {
    if (executive.waitForEnd(std::chrono::milliseconds(1))) {
      break;
    }
    if (!args.free_run && !until_signal && std::chrono::steady_clock::now() >= t_end) {
      break;
    }
    stop_signal = waitForStopSignal(std::chrono::milliseconds(50));
  }
  return stop_signal;
}

RunReport reportOf(const RtArguments& args, const hal::RobotConfig& config,
                   const RtSetupReport& setup, const RunObjects& run, int stop_signal) {
  RunReport report;
  report.robot = config.name;
  report.robot_file = args.robot;
  report.hal = args.hal;
  report.reference = run.comms ? "dds" : args.reference;
  report.interpolation = args.interpolation;
  report.rt_ok = setup.allOk();
  report.rt_steps = setup.steps;
  report.setpoints_sent = run.reference->setpointsSent();
  report.setpoints_rejected = run.reference->setpointsRejected();
  if (run.comms) {
    const DdsCommsCounters c = run.comms->counters();
    report.setpoints_sent = c.setpoints_received;
    report.setpoints_rejected = c.setpoints_rejected;
  }
  fillFromExecutive(report, *run.executive, run.controller->status(), config);
  report.stop_signal = stop_signal;
  report.final_outputs_safe = run.executive->stats().final_safe_cycle;
  // Only the bench mock can say what its actuators got last; on other
  // backends the report says the final safe cycle was written.
  const hal::mock::MockHardware* mock = run.backend->mock();
  for (std::size_t i = 0; mock != nullptr && i < mock->actuatorCount(); ++i) {
    report.final_outputs_safe =
        report.final_outputs_safe && mock->appliedOutput(i) == mock->safeOutput(i);
  }
  return report;
}

/// The histogram and report files, the summary, and the exit status: a run
/// that ended in FAULT or ESTOP fails.
int finishRun(const RtArguments& args, const RunReport& report, const RunObjects& run) {
  try {
    if (!args.histogram_path.empty()) {
      writeCyclictestHistogramFile(args.histogram_path, run.executive->wakeupLatency());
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
    if (const std::string r = run.backend->canFaultReport(); !r.empty()) {
      std::fprintf(stderr, "skillsynth-rt: hal can: %s\n", r.c_str());
    }
    return kExitFailed;
  }
  return 0;
}

}  // namespace

int runController(const RtArguments& args) {
  RunInputs in;
  ReferenceOptions ref_options;
  try {
    in = loadInputs(args);
    ref_options = referenceOptions(args);
    if (args.source == "dds" && args.free_run) {
      throw BadInput("--free-run needs --source reference");
    }
    if (args.source == "dds") {
      checkDdsSecurity(args);
    }
  } catch (const BadInput& e) {
    std::fprintf(stderr, "skillsynth-rt: %s\n", e.what());
    return kExitBadInput;
  }
  const ExecutiveOptions exec_options = executiveOptions(args, in.config);
  RunObjects run;
  try {
    run = buildRun(args, in, ref_options, exec_options);
  } catch (const BuildFailed& e) {
    std::fprintf(stderr, "skillsynth-rt: %s\n", e.what());
    return e.exitCode();
  }
  hal::HardwareInterface& hardware = run.backend->hardware();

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
  SafeStop safe_stop(*run.executive, hardware);
  const RtSetupReport thread_setup = run.executive->start(args.allow_non_rt);
  setup.steps.insert(setup.steps.end(), thread_setup.steps.begin(), thread_setup.steps.end());
  if (!acceptSetup(thread_setup, args.allow_non_rt)) {
    return kExitFailed;
  }
  if (!setup.allOk()) {
    std::fprintf(stderr,
                 "skillsynth-rt: warning: running WITHOUT real-time guarantees "
                 "(--allow-non-rt); latency figures are not those of an RT box\n");
  }
  if (const int failed = startSource(args, run, safe_stop); failed != 0) {
    return failed;
  }

  const int stop_signal = waitForRunEnd(args, *run.executive);
  // Safe outputs and the HAL stopped before anything else goes away.
  safe_stop.release();
  if (run.comms) {
    run.comms->stop();
  }
  run.reference->stop();
  dma_hold.release();
  return finishRun(args, reportOf(args, in.config, setup, run, stop_signal), run);
}

}  // namespace skillsynth::rt::app
