// skillsynth-rt: the RT process. Loads a robot description, builds the HAL,
// the controller and the cyclic executive, sets the process up for real time
// (rt_setup.hpp), runs the loop fed by the DDS comms thread (--source dds,
// the default: setpoints, commands, state and status over Cyclone DDS on
// --domain N, until SIGINT/SIGTERM or --duration) or by a built-in reference
// (--source reference) for --duration seconds, and reports timing,
// supervisor state and tracking.
//
// Exit status: 0 success; 1 the run failed (RT set-up refused without
// --allow-non-rt, a fault was reached, the HAL did not start); 2 bad usage or
// bad input (arguments, robot description).

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>
#include <string>

#include "skillsynth/hal/config_error.hpp"
#include "skillsynth/hal/mock/mock_hardware.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/rt/atomic_file.hpp"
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

constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;

std::atomic<bool> g_interrupted{false};

extern "C" void onSignal(int /*signal*/) {
  g_interrupted.store(true);
}

struct Arguments {
  std::string robot = "config/gifu_hand.yaml";
  std::string hal = "mock";
  std::string source = "dds";  // dds | reference
  std::uint32_t domain = 0;    // DDS domain of --source dds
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
  int priority = -1;  // -1: from the robot description
  int cpu = -2;       // -2: from the robot description
  double step_rad = 0.2;
  double sine_amplitude_rad = 0.2;
  double sine_hz = 0.5;
  std::uint32_t status_every = 10;
};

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
  if (args.hal != "mock") {
    std::fprintf(stderr,
                 "skillsynth-rt: --hal %s: not built in this build (only the bench mock, "
                 "--hal mock, is available)\n",
                 args.hal.c_str());
    return kExitBadInput;
  }
  if (args.priority >= 0) {
    config.rt_priority = args.priority;
  }
  if (args.cpu >= -1) {
    config.cpu = args.cpu;
  }

  rt::ReferenceOptions ref_options;
  ref_options.kind = args.reference == "sine" ? rt::ReferenceKind::kSine : rt::ReferenceKind::kStep;
  ref_options.step_rad = args.step_rad;
  ref_options.amplitude_rad = args.sine_amplitude_rad;
  ref_options.frequency_hz = args.sine_hz;
  rt::ControllerOptions controller_options;
  controller_options.interpolation = args.interpolation == "linear" ? rt::InterpolationMode::kLinear
                                                                    : rt::InterpolationMode::kHold;

  // Everything the loop touches is allocated here, before the RT thread exists.
  std::unique_ptr<hal::mock::MockHardware> hardware;
  std::unique_ptr<rt::Controller> controller;
  auto channels = std::make_unique<rt::ControllerChannels>();
  std::unique_ptr<rt::ReferenceSource> reference;
  std::unique_ptr<rt::DdsComms> comms;
  const bool use_dds = args.source == "dds";
  if (use_dds && args.free_run) {
    std::fprintf(stderr, "skillsynth-rt: --free-run needs --source reference\n");
    return kExitBadInput;
  }
  try {
    hardware = std::make_unique<hal::mock::MockHardware>(config, hal::mock::MockOptions{});
    controller = std::make_unique<rt::Controller>(config, controller_options);
    reference = std::make_unique<rt::ReferenceSource>(config, ref_options, *channels);
    if (use_dds) {
      rt::DdsCommsOptions comms_options;
      comms_options.domain_id = args.domain;
      comms_options.state_decimation = args.state_decimation;
      comms_options.status_rate_hz = args.status_rate_hz;
      comms = std::make_unique<rt::DdsComms>(*channels, config, comms_options);
    }
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "skillsynth-rt: %s: %s\n", args.robot.c_str(), e.what());
    return kExitBadInput;
  }

  rt::ExecutiveOptions exec_options;
  exec_options.mode = args.free_run ? rt::ClockMode::kFreeRun : rt::ClockMode::kRealTime;
  exec_options.period_ns = config.period_ns;
  // The mock plant advances exactly one period per write, whatever the wall
  // clock did: the controller must see the same grid, or wake-up jitter on a
  // loaded machine differentiates into false velocity-limit faults.
  exec_options.control_time = rt::ControlTime::kDeadline;
  exec_options.status_every_cycles = args.status_every;
  exec_options.rt.priority = config.rt_priority;
  exec_options.rt.cpu = config.cpu;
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
      hardware->stop();
      return kExitFailed;
    }
  }
  if (!setup.allOk()) {
    std::fprintf(stderr,
                 "skillsynth-rt: warning: running WITHOUT real-time guarantees "
                 "(--allow-non-rt); latency figures are not those of an RT box\n");
  }
  if (use_dds) {
    comms->start();  // non-RT thread; throws naming the DDS call that failed
  } else if (!args.free_run) {
    reference->start();
  }

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  const auto t_end = std::chrono::steady_clock::now() + std::chrono::nanoseconds(duration_ns);
  while (!g_interrupted.load()) {
    if (executive->waitForEnd(std::chrono::milliseconds(50))) {
      break;
    }
    const bool until_signal = use_dds && !args.duration_given;
    if (!args.free_run && !until_signal && std::chrono::steady_clock::now() >= t_end) {
      break;
    }
  }
  executive->stop();
  if (comms) {
    comms->stop();
  }
  reference->stop();
  hardware->stop();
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

  try {
    if (!args.histogram_path.empty()) {
      rt::writeCyclictestHistogramFile(args.histogram_path, executive->wakeupLatency());
    }
    if (!args.report_path.empty()) {
      rt::writeFileAtomically(args.report_path, rt::toJson(report));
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
    return kExitFailed;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Arguments args;
  CLI::App app{"skillsynth-rt: the real-time PD loop of skillsynth, on a robot or a bench mock"};
  app.add_option("--robot", args.robot, "robot description (YAML)")->capture_default_str();
  app.add_option("--hal", args.hal, "hardware backend: mock (daq, can: not built in this build)")
      ->capture_default_str()
      ->check(CLI::IsMember({"mock", "daq", "can"}));
  app.add_option("--source", args.source,
                 "setpoint source: dds (the comms thread on --domain) or reference (built-in; "
                 "implied by --reference)")
      ->capture_default_str()
      ->check(CLI::IsMember({"dds", "reference"}));
  app.add_option("--domain", args.domain, "DDS domain id of --source dds")->capture_default_str();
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
  try {
    return run(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skillsynth-rt: %s\n", e.what());
    return kExitFailed;
  }
}
