// `skillsynth teleop`: live teleoperation (issue 17). Marker packets from a
// mocap system (or `mocap-replay`) arrive over UDP; each frame becomes a
// setpoint through the hand frame, the calibration M and per-finger IK
// (teleop/teleop_mapper.hpp) and is published over DDS with its capture
// time as the stamp, through the same writer and status watch as `play`. A
// frame that does not arrive within 1.5 frame periods is a missing step
// (extrapolate each finger for at most N frames, then hold). Nothing
// non-finite is ever published. `--record` keeps the desired angles as a
// tape `prepare` accepts. While it runs it measures packet received ->
// setpoint applied on the RT side (from the controller's JointState) and
// the IK time per frame.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "domain_options.hpp"
#include "marker_options.hpp"
#include "skillsynth/hal/joint_types.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/host/calib/calibration_file.hpp"
#include "skillsynth/host/dds/controller_client.hpp"
#include "skillsynth/host/dds/interrupt.hpp"
#include "skillsynth/host/dds/state_stats.hpp"
#include "skillsynth/host/dds/status_text.hpp"
#include "skillsynth/host/dds/stream_watch.hpp"
#include "skillsynth/host/dds/teleop_status.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/kinematics/kinematics_config.hpp"
#include "skillsynth/host/recording.hpp"
#include "skillsynth/host/teleop/capture_clock.hpp"
#include "skillsynth/host/teleop/marker_packet.hpp"
#include "skillsynth/host/teleop/marker_take.hpp"
#include "skillsynth/host/teleop/tape_recorder.hpp"
#include "skillsynth/host/teleop/teleop_mapper.hpp"
#include "skillsynth/host/teleop/udp_socket.hpp"

namespace skillsynth::cli {
namespace {

namespace tp = host::teleop;
namespace dds = host::dds;
using host::InputError;

struct TeleopOptions {
  std::string description = "config/gifu_hand.yaml";
  std::string calib;
  MarkerOptions markers;
  std::string record;
  double rate_hz = 30.0;
  int extrapolate = 3;
  double jump_mm = 30.0;
  double reach_mm = 5.0;
  double duration_s = 0.0;
  double idle_exit_s = 0.0;
  double wait_s = 5.0;
  std::uint32_t domain = 0;
  std::string security;
  std::string robot;
  bool enable = false;
  bool json = false;
};

tp::TeleopMapConfig mapConfig(const TeleopOptions& o) {
  const MarkerBindings markers = resolveMarkers(o.markers);
  tp::TeleopMapConfig c;
  c.base_ids = markers.base_ids;
  c.fingers = markers.fingers;
  c.m = host::calib::readCalibrationYaml(o.calib);
  c.policy.extrapolate_frames = o.extrapolate;
  c.policy.jump_mm = o.jump_mm;
  c.policy.reach_tolerance_mm = o.reach_mm;
  return c;
}

double median(std::vector<double> v) {
  if (v.empty()) {
    return 0.0;
  }
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

int runTeleop(const TeleopOptions& o) {
  // Everything that can be refused is checked before the first setpoint.
  const tp::TeleopMapConfig config = mapConfig(o);
  const auto robot = host::kinematics::loadRobotKinematics(o.description);
  const hal::RobotConfig hal_config = hal::loadRobotConfig(o.description);
  std::string address;
  std::uint16_t port = 0;
  tp::parseEndpoint(o.markers.listen, "--listen", address, port);
  if (o.enable && o.robot.empty()) {
    throw InputError("--enable needs --robot ID (the controller refuses an enable to any robot)");
  }
  tp::UdpReceiver receiver(address, port);

  dds::installInterruptHandler();
  const dds::Domain domain(o.domain, o.security);
  dds::Writer<dds::Setpoint> writer(domain);
  dds::Reader<dds::Status> status_reader(domain);
  dds::Reader<dds::State> state_reader(domain);
  const auto wait =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(o.wait_s));
  const auto status = dds::waitForStatus(status_reader, o.robot, wait);
  if (!status) {
    std::cerr << "skillsynth teleop: no controller status within " << o.wait_s
              << " s; nothing sent\n";
    return kExitFailed;
  }
  if (status->safety_state == skillsynth_proto_SAFETY_STATE_FAULT ||
      status->safety_state == skillsynth_proto_SAFETY_STATE_ESTOP) {
    std::cerr << "skillsynth teleop: the controller is in " << dds::stateName(status->safety_state)
              << " (reset it first); nothing sent\n";
    return kExitFailed;
  }
  const std::vector<std::string> names = dds::jointNamesOf(*status);
  std::vector<tp::JointLimit> limits;
  for (const std::string& n : names) {
    const auto it = std::find_if(hal_config.actuators.begin(), hal_config.actuators.end(),
                                 [&](const auto& a) { return a.name == n; });
    if (it == hal_config.actuators.end()) {
      throw InputError(o.description + ": no actuator '" + n + "', which the controller has");
    }
    limits.push_back(
        {it->limits.position_min_rad, it->limits.position_max_rad, it->limits.velocity_max_rad_s});
  }
  // Start from where the hand is: untracked joints stay there.
  std::optional<dds::State> now;
  const std::int64_t until = dds::monotonicNs() + wait.count();
  while (!now && dds::monotonicNs() < until) {
    (void)state_reader.wait(std::chrono::milliseconds(50));
    now = state_reader.takeLatest();
  }
  if (!now || now->joint_count != names.size()) {
    std::cerr << "skillsynth teleop: no joint state from the controller; nothing sent\n";
    return kExitFailed;
  }
  std::vector<double> start(now->position_rad, now->position_rad + names.size());
  tp::TeleopMapper mapper(robot, config, names, limits, start);
  tp::TapeRecorder tape(names);

  if (!writer.waitForReaders(1, std::chrono::duration_cast<std::chrono::milliseconds>(wait))) {
    std::cerr << "skillsynth teleop: no setpoint reader matched yet; streaming anyway\n";
  }
  // With --enable the controller is enabled when the first frame is there,
  // not before: an enabled controller without a stream goes to HOLD after its
  // setpoint timeout (0.2 s on the Gifu hand).
  const auto enable_now = [&]() -> std::optional<dds::StreamFailure> {
    const dds::CommandResult r =
        dds::sendCommand(domain, o.robot, skillsynth_proto_COMMAND_ENABLE, std::chrono::seconds(5));
    if (!r.accepted) {
      return dds::StreamFailure{
          "enable",
          "enable " + (r.acknowledged ? "refused: " + r.reason : std::string("not acknowledged"))};
    }
    return std::nullopt;
  };
  // Teleop's own counters for the console (TeleopStatus); a secure host
  // whose permissions do not grant the topic teleoperates without it.
  std::optional<dds::Writer<dds::TeleopStatus>> status_writer;
  try {
    status_writer.emplace(domain);
  } catch (const std::runtime_error& e) {
    std::cerr << "skillsynth teleop: no TeleopStatus for the console (" << e.what() << ")\n";
  }
  std::optional<dds::StreamWatch> watch;
  watch.emplace(*status);
  std::cerr << "skillsynth teleop: listening on " << address << ":" << receiver.port()
            << ", controller " << dds::stateName(status->safety_state) << ", "
            << config.fingers.size() << " finger(s)\n";

  dds::Setpoint msg{};
  std::memcpy(msg.robot_id, o.robot.c_str(), std::min(o.robot.size(), sizeof(msg.robot_id) - 1));
  msg.joint_count = static_cast<std::uint32_t>(names.size());
  msg.mode = skillsynth_proto_SETPOINT_MODE_POSITION;
  std::uint64_t sequence = static_cast<std::uint64_t>(dds::monotonicNs() / 1000);
  tp::CaptureClock clock;
  std::map<std::uint64_t, std::int64_t> received_of;  // sequence -> packet received
  std::vector<std::int64_t> apply_latency_ns;
  std::vector<double> ik_s;
  std::vector<double> frame_dt_s;
  std::optional<dds::StreamFailure> failure;
  tp::TeleopCounters& counters = mapper.counters();

  const auto publish = [&](const std::vector<double>& q, std::int64_t stamp_ns) {
    for (std::size_t j = 0; j < names.size(); ++j) {
      // The mapper never yields a non-finite value; this is the last guard.
      msg.position_rad[j] = std::isfinite(q[j]) ? q[j] : msg.position_rad[j];
    }
    msg.sequence_number = ++sequence;
    msg.stamp_ns = stamp_ns;
    writer.write(msg);
    ++counters.setpoints_sent;
  };
  for (std::size_t j = 0; j < names.size(); ++j) {
    msg.position_rad[j] = start[j];
  }
  std::vector<dds::Status> statuses;
  std::vector<dds::State> states;
  const auto poll = [&](bool ended) {
    statuses.clear();
    status_reader.takeAll(statuses);
    for (const auto& st : statuses) {
      if (o.robot.empty() || dds::robotIdOf(st.robot_id) == o.robot) {
        const auto f = ended ? watch->updateAfterEnd(st) : watch->update(st);
        if (f && !failure) {
          failure = f;
        }
      }
    }
    states.clear();
    state_reader.takeAll(states);
    for (const auto& st : states) {
      const auto it = received_of.find(st.setpoint_sequence);
      if (it != received_of.end() && st.setpoint_applied_ns != 0) {
        apply_latency_ns.push_back(st.setpoint_applied_ns - it->second);
        received_of.erase(received_of.begin(), std::next(it));
      }
    }
    while (received_of.size() > 4096) {
      received_of.erase(received_of.begin());
    }
  };

  // The live figures the console shows: the last frames' arrival, latency
  // and IK time (kLiveFrames of each), published 5 times a second.
  constexpr std::size_t kLiveFrames = 300;
  std::deque<std::int64_t> arrivals_ns;
  std::int64_t last_teleop_status_ns = 0;
  const auto last_of = [&](const auto& all) {
    using V = typename std::decay_t<decltype(all)>::value_type;
    return std::vector<V>(
        all.end() - static_cast<std::ptrdiff_t>(std::min(all.size(), kLiveFrames)), all.end());
  };
  const auto publish_teleop_status = [&](std::uint8_t phase, const char* failure_kind) {
    if (!status_writer) {
      return;
    }
    dds::TeleopStatus ts{};
    std::memcpy(ts.robot_id, o.robot.c_str(), std::min(o.robot.size(), sizeof(ts.robot_id) - 1));
    ts.stamp_ns = dds::monotonicNs();
    ts.phase = phase;
    ts.fingers = static_cast<std::uint8_t>(config.fingers.size());
    ts.frames = counters.frames;
    ts.bad_packets = counters.bad_packets;
    ts.lost_frames = counters.lost_frames;
    ts.late_frames = counters.late_frames;
    ts.timeouts = counters.timeouts;
    ts.base_occluded = counters.base_occluded;
    ts.tip_occluded = counters.tip_occluded;
    ts.jumps = counters.jumps;
    ts.relocks = counters.relocks;
    ts.unreachable = counters.unreachable;
    ts.joint_limited = counters.joint_limited;
    ts.velocity_limited = counters.velocity_limited;
    ts.extrapolated = counters.extrapolated;
    ts.held = counters.held;
    ts.non_finite = counters.non_finite;
    ts.setpoints_sent = counters.setpoints_sent;
    while (!arrivals_ns.empty() && arrivals_ns.front() < ts.stamp_ns - 1'000'000'000) {
      arrivals_ns.pop_front();
    }
    ts.frame_rate_hz = static_cast<double>(arrivals_ns.size());  // frames in the last second
    const dds::LatencyFigures applied = dds::latencyFigures(last_of(apply_latency_ns));
    ts.received_to_applied = {applied.p50_us, applied.p99_us, applied.max_us};
    std::vector<std::int64_t> ik_recent;
    for (const double v : last_of(ik_s)) {
      ik_recent.push_back(static_cast<std::int64_t>(v * 1e9));
    }
    const dds::LatencyFigures ik = dds::latencyFigures(ik_recent);
    ts.ik_per_frame = {ik.p50_us, ik.p99_us, ik.max_us};
    if (failure_kind != nullptr) {
      std::strncpy(ts.failure, failure_kind, sizeof(ts.failure) - 1);
    }
    try {
      status_writer->write(ts);
    } catch (const std::runtime_error& e) {
      std::cerr << "skillsynth teleop: TeleopStatus not written (" << e.what() << ")\n";
      status_writer.reset();
    }
    last_teleop_status_ns = ts.stamp_ns;
  };
  publish_teleop_status(skillsynth_proto_TELEOP_WAITING, nullptr);

  const bool tty = isatty(STDERR_FILENO) != 0;
  const std::int64_t t_start = dds::monotonicNs();
  std::int64_t last_packet_ns = 0;
  std::int64_t last_progress_ns = t_start;
  double period_s = 1.0 / o.rate_hz;
  std::optional<std::uint32_t> last_frame;
  std::uint64_t last_capture_us = 0;
  std::vector<std::uint8_t> bytes;
  tp::MarkerPacket packet;
  std::string error;
  while (!dds::interrupted() && !failure) {
    const std::int64_t t = dds::monotonicNs();
    if (o.duration_s > 0.0 && t - t_start > static_cast<std::int64_t>(o.duration_s * 1e9)) {
      break;
    }
    if (!last_frame && t - t_start > wait.count()) {
      std::cerr << "skillsynth teleop: no marker packet on " << o.markers.listen << " within "
                << o.wait_s << " s\n";
      failure = dds::StreamFailure{"no_mocap", "no marker packet within --wait"};
      break;
    }
    if (last_frame && o.idle_exit_s > 0.0 &&
        t - last_packet_ns > static_cast<std::int64_t>(o.idle_exit_s * 1e9)) {
      break;
    }
    const auto timeout = std::chrono::nanoseconds(
        last_frame ? static_cast<std::int64_t>(1.5 * period_s * 1e9) : 100'000'000);
    std::int64_t received_ns = 0;
    if (receiver.receive(timeout, bytes, received_ns)) {
      if (!tp::decodeMarkerPacket(bytes, packet, error)) {
        ++counters.bad_packets;
        continue;
      }
      if (last_frame && packet.frame <= *last_frame) {
        ++counters.late_frames;
        continue;
      }
      if (!last_frame && o.enable) {
        failure = enable_now();
        if (failure) {
          break;
        }
        // The baseline for rejections and HOLD: the status after the enable.
        const auto after =
            dds::waitForStatus(status_reader, o.robot, std::chrono::milliseconds(500));
        if (after) {
          watch.emplace(*after);
        }
      }
      double dt_s = period_s;
      if (last_frame) {
        const std::uint32_t gap = packet.frame - *last_frame;
        counters.lost_frames += gap - 1;
        if (packet.capture_us > last_capture_us) {
          const double per_frame =
              static_cast<double>(packet.capture_us - last_capture_us) * 1e-6 / gap;
          frame_dt_s.push_back(per_frame);
          period_s = std::clamp(per_frame, 1e-3, 0.5);
          dt_s = per_frame * gap;
        }
      }
      last_frame = packet.frame;
      last_capture_us = packet.capture_us;
      last_packet_ns = received_ns;
      arrivals_ns.push_back(received_ns);
      const std::vector<double>& q = mapper.onFrame(packet, dt_s);
      ik_s.push_back(mapper.lastIkSeconds());
      publish(q, clock.stampOf(packet.capture_us, received_ns));
      received_of[sequence] = received_ns;
      tape.add(packet.frame, q);
    } else if (last_frame) {
      ++counters.timeouts;
      publish(mapper.onMissingFrame(period_s),
              clock.stampAfter(static_cast<std::int64_t>(period_s * 1e9)));
    }
    poll(false);
    if (t - last_teleop_status_ns > 200'000'000) {
      publish_teleop_status(
          last_frame ? skillsynth_proto_TELEOP_STREAMING : skillsynth_proto_TELEOP_WAITING,
          nullptr);
    }
    if (t - last_progress_ns > (tty ? 200'000'000 : 1'000'000'000)) {
      last_progress_ns = t;
      std::fprintf(stderr,
                   "%steleop: frames %llu  %s  lost %llu late %llu timeouts %llu occluded %llu "
                   "jumps %llu unreachable %llu held %llu%s",
                   tty ? "\r" : "", static_cast<unsigned long long>(counters.frames),
                   dds::stateName(watch->latest().safety_state),
                   static_cast<unsigned long long>(counters.lost_frames),
                   static_cast<unsigned long long>(counters.late_frames),
                   static_cast<unsigned long long>(counters.timeouts),
                   static_cast<unsigned long long>(counters.tip_occluded) +
                       static_cast<unsigned long long>(counters.base_occluded),
                   static_cast<unsigned long long>(counters.jumps),
                   static_cast<unsigned long long>(counters.unreachable),
                   static_cast<unsigned long long>(counters.held), tty ? "\033[K" : "\n");
    }
  }
  const bool was_interrupted = dds::interrupted() && !failure;
  msg.mode = skillsynth_proto_SETPOINT_MODE_HOLD;  // hold now, not after the watchdog
  msg.sequence_number = ++sequence;
  msg.stamp_ns = clock.stampAfter(static_cast<std::int64_t>(period_s * 1e9));
  writer.write(msg);
  // The last setpoints' application: a few cycles' state samples.
  const std::int64_t drain_until = dds::monotonicNs() + 300'000'000;
  while (dds::monotonicNs() < drain_until) {
    (void)state_reader.wait(std::chrono::milliseconds(20));
    poll(true);
  }
  if (!failure && counters.setpoints_sent > 0) {
    failure = watch->notFollowed();
  }
  const double tape_rate_hz = 1.0 / std::max(median(frame_dt_s), 1e-3);
  if (!o.record.empty() && tape.rows() > 0) {
    host::writeRecording(o.record,
                         tape.recording(frame_dt_s.empty() ? o.rate_hz : tape_rate_hz,
                                        "skillsynth teleop: desired angles, one row per mocap "
                                        "frame (lost frames interpolated)"));
  }
  const dds::LatencyFigures latency = dds::latencyFigures(apply_latency_ns);
  std::vector<std::int64_t> ik_ns;
  ik_ns.reserve(ik_s.size());
  for (const double s : ik_s) {
    ik_ns.push_back(static_cast<std::int64_t>(s * 1e9));
  }
  const dds::LatencyFigures ik = dds::latencyFigures(ik_ns);
  const char* result = failure ? "failed" : was_interrupted ? "interrupted" : "done";
  publish_teleop_status(failure ? skillsynth_proto_TELEOP_FAILED : skillsynth_proto_TELEOP_DONE,
                        failure ? failure->kind.c_str() : nullptr);
  std::fprintf(stderr,
               "%steleop: %s after %llu frames, %llu setpoints; received -> applied p50 %.0f p99 "
               "%.0f us (%zu); IK per frame p50 %.1f p99 %.1f us\n",
               tty ? "\r\033[K" : "", result, static_cast<unsigned long long>(counters.frames),
               static_cast<unsigned long long>(counters.setpoints_sent), latency.p50_us,
               latency.p99_us, latency.count, ik.p50_us, ik.p99_us);
  if (failure) {
    std::fprintf(stderr, "skillsynth teleop: %s\n", failure->reason.c_str());
  }
  if (o.json) {
    nlohmann::json j{{"result", result},
                     {"counters", counters.toJson()},
                     {"fingers", config.fingers.size()},
                     {"received_to_applied", dds::toJson(latency)},
                     {"ik_per_frame", dds::toJson(ik)},
                     {"frame_rate_hz", frame_dt_s.empty() ? 0.0 : tape_rate_hz},
                     {"setpoints_rejected", watch->rejected()},
                     {"tape", o.record.empty() ? nlohmann::json() : nlohmann::json(o.record)},
                     {"tape_rows", tape.rows()}};
    if (failure) {
      j["failure"] = failure->kind;
      j["reason"] = failure->reason;
    }
    std::cout << j.dump() << "\n";
  }
  return failure ? kExitFailed : kExitOk;
}

const CommandRegistration kRegistration{
    "teleop",
    "teleoperate: mocap marker packets over UDP -> hand frame -> calibration -> IK -> setpoints "
    "over DDS; --record keeps the tape",
    [](CLI::App& sub) {
      auto o = std::make_shared<TeleopOptions>();
      sub.add_option("--calib", o->calib, "calibration YAML (skillsynth calibrate)")->required();
      addMarkerOptions(sub, o->markers);
      sub.add_option("--description", o->description, "robot description (kinematics and limits)")
          ->capture_default_str();
      sub.add_option("--record", o->record, "write the desired angles as a tape (recording CSV)");
      sub.add_option("--rate", o->rate_hz, "mocap frame rate until measured from the stream")
          ->capture_default_str()
          ->check(CLI::Range(1.0, 1000.0));
      sub.add_option("--extrapolate", o->extrapolate,
                     "frames a finger without a target keeps moving before it is held (N)")
          ->capture_default_str()
          ->check(CLI::Range(0, 100));
      sub.add_option("--jump-mm", o->jump_mm, "largest fingertip step per frame accepted")
          ->capture_default_str()
          ->check(CLI::PositiveNumber);
      sub.add_option("--reach-mm", o->reach_mm, "IK miss above which a target is unreachable")
          ->capture_default_str()
          ->check(CLI::PositiveNumber);
      sub.add_option("--duration", o->duration_s, "stop after S seconds (0: until Ctrl-C)")
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--idle-exit", o->idle_exit_s,
                     "stop when no packet arrived for S seconds (0: never)")
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--wait", o->wait_s, "seconds to wait for the controller and the first packet")
          ->capture_default_str()
          ->check(CLI::NonNegativeNumber);
      addDomainOptions(sub, o->domain, o->security);
      addRobotOption(sub, o->robot);
      sub.add_flag("--enable", o->enable, "send enable (needs --robot) before streaming");
      sub.add_flag("--json", o->json, "print a JSON summary on stdout");
      return [o] { return runTeleop(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
