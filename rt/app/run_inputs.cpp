#include "run_inputs.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string>

#include "skillsynth/can/can_config_loader.hpp"
#include "skillsynth/drivers/daq/daq_config_loader.hpp"
#include "skillsynth/hal/config_error.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/proto/network_scope.hpp"
#include "skillsynth/proto/security_files.hpp"

namespace skillsynth::rt::app {

namespace daq = skillsynth::drivers::daq;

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

}  // namespace skillsynth::rt::app
