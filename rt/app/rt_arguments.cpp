#include "rt_arguments.hpp"

#include <CLI/CLI.hpp>

namespace skillsynth::rt::app {

void addRtOptions(CLI::App& app, RtArguments& args) {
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
}

}  // namespace skillsynth::rt::app
