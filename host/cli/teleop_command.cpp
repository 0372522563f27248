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

/// One teleoperation session: checked before the first setpoint, then the
/// controller met, the frames streamed, and the end held and reported.
class TeleopSession {
 public:
  /// Everything that can be refused before DDS is touched; throws
  /// InputError naming the option or file.
  explicit TeleopSession(const TeleopOptions& o)
      : o_(o),
        config_(mapConfig(o)),
        robot_(host::kinematics::loadRobotKinematics(o.description)),
        hal_config_(hal::loadRobotConfig(o.description)),
        wait_(std::chrono::duration_cast<std::chrono::nanoseconds>(
            std::chrono::duration<double>(o.wait_s))) {
    tp::parseEndpoint(o.markers.listen, "--listen", address_, port_);
    if (o.enable && o.robot.empty()) {
      throw InputError("--enable needs --robot ID (the controller refuses an enable to any robot)");
    }
    receiver_ = std::make_unique<tp::UdpReceiver>(address_, port_);
  }

  int run() {
    dds::installInterruptHandler();
    domain_.emplace(o_.domain, o_.security);
    writer_.emplace(*domain_);
    status_reader_.emplace(*domain_);
    state_reader_.emplace(*domain_);
    if (!meetController()) {
      return kExitFailed;
    }
    publishTeleopStatus(skillsynth_proto_TELEOP_WAITING, nullptr);
    stream();
    return finish();
  }

 private:
  /// The controller's status and state, the mapper started where the hand
  /// is; false (said) when the controller is missing or faulted.
  bool meetController() {
    const auto status = dds::waitForStatus(*status_reader_, o_.robot, wait_);
    if (!status) {
      std::cerr << "skillsynth teleop: no controller status within " << o_.wait_s
                << " s; nothing sent\n";
      return false;
    }
    if (status->safety_state == skillsynth_proto_SAFETY_STATE_FAULT ||
        status->safety_state == skillsynth_proto_SAFETY_STATE_ESTOP) {
      std::cerr << "skillsynth teleop: the controller is in "
                << dds::stateName(status->safety_state) << " (reset it first); nothing sent\n";
      return false;
    }
    names_ = dds::jointNamesOf(*status);
    std::vector<tp::JointLimit> limits;
    for (const std::string& n : names_) {
      const auto it = std::find_if(hal_config_.actuators.begin(), hal_config_.actuators.end(),
                                   [&](const auto& a) { return a.name == n; });
      if (it == hal_config_.actuators.end()) {
        throw InputError(o_.description + ": no actuator '" + n + "', which the controller has");
      }
      limits.push_back({it->limits.position_min_rad, it->limits.position_max_rad,
                        it->limits.velocity_max_rad_s});
    }
    // Start from where the hand is: untracked joints stay there.
    const std::optional<dds::State> now = dds::waitForState(*state_reader_, o_.robot, wait_);
    if (!now || now->joint_count != names_.size()) {
      std::cerr << "skillsynth teleop: no joint state from the controller; nothing sent\n";
      return false;
    }
    const std::vector<double> start(now->position_rad, now->position_rad + names_.size());
    mapper_ = std::make_unique<tp::TeleopMapper>(robot_, config_, names_, limits, start);
    tape_ = std::make_unique<tp::TapeRecorder>(names_);

    if (!writer_->waitForReaders(1, std::chrono::duration_cast<std::chrono::milliseconds>(wait_))) {
      std::cerr << "skillsynth teleop: no setpoint reader matched yet; streaming anyway\n";
    }
    // Teleop's own counters for the console (TeleopStatus); a secure host
    // whose permissions do not grant the topic teleoperates without it.
    try {
      status_writer_.emplace(*domain_);
    } catch (const std::runtime_error& e) {
      std::cerr << "skillsynth teleop: no TeleopStatus for the console (" << e.what() << ")\n";
    }
    watch_.emplace(*status);
    std::cerr << "skillsynth teleop: listening on " << address_ << ":" << receiver_->port()
              << ", controller " << dds::stateName(status->safety_state) << ", "
              << config_.fingers.size() << " finger(s)\n";

    std::memcpy(msg_.robot_id, o_.robot.c_str(),
                std::min(o_.robot.size(), sizeof(msg_.robot_id) - 1));
    msg_.joint_count = static_cast<std::uint32_t>(names_.size());
    msg_.mode = skillsynth_proto_SETPOINT_MODE_POSITION;
    sequence_ = static_cast<std::uint64_t>(dds::monotonicNs() / 1000);
    for (std::size_t j = 0; j < names_.size(); ++j) {
      msg_.position_rad[j] = start[j];
    }
    return true;
  }

  /// With --enable the controller is enabled when the first frame is there,
  /// not before: an enabled controller without a stream goes to HOLD after
  /// its setpoint timeout (0.2 s on the Gifu hand).
  [[nodiscard]] std::optional<dds::StreamFailure> enableNow() const {
    const dds::CommandResult r = dds::sendCommand(
        *domain_, o_.robot, skillsynth_proto_COMMAND_ENABLE, std::chrono::seconds(5));
    if (!r.accepted) {
      return dds::StreamFailure{
          "enable",
          "enable " + (r.acknowledged ? "refused: " + r.reason : std::string("not acknowledged"))};
    }
    return std::nullopt;
  }

  void publish(const std::vector<double>& q, std::int64_t stamp_ns) {
    for (std::size_t j = 0; j < names_.size(); ++j) {
      // The mapper never yields a non-finite value; this is the last guard.
      msg_.position_rad[j] = std::isfinite(q[j]) ? q[j] : msg_.position_rad[j];
    }
    msg_.sequence_number = ++sequence_;
    msg_.stamp_ns = stamp_ns;
    writer_->write(msg_);
    ++mapper_->counters().setpoints_sent;
  }

  /// The controller's status (a stream failure) and state (when each
  /// setpoint was applied); `ended`: after the stream's last setpoint.
  void poll(bool ended) {
    statuses_.clear();
    status_reader_->takeAll(statuses_);
    const auto f = watch_->updateFrom(statuses_, o_.robot, ended);
    if (f && !failure_) {
      failure_ = f;
    }
    states_.clear();
    state_reader_->takeAll(states_);
    for (const auto& st : states_) {
      const auto it = received_of_.find(st.setpoint_sequence);
      if (it != received_of_.end() && st.setpoint_applied_ns != 0) {
        apply_latency_ns_.push_back(st.setpoint_applied_ns - it->second);
        received_of_.erase(received_of_.begin(), std::next(it));
      }
    }
    while (received_of_.size() > 4096) {
      received_of_.erase(received_of_.begin());
    }
  }

  /// The last kLiveFrames of `all`.
  template <typename T>
  static std::vector<T> lastOf(const std::vector<T>& all) {
    return std::vector<T>(
        all.end() - static_cast<std::ptrdiff_t>(std::min(all.size(), kLiveFrames)), all.end());
  }

  /// The live figures the console shows: the last frames' arrival, latency
  /// and IK time, published 5 times a second.
  void publishTeleopStatus(std::uint8_t phase, const char* failure_kind) {
    if (!status_writer_) {
      return;
    }
    const tp::TeleopCounters& counters = mapper_->counters();
    dds::TeleopStatus ts{};
    std::memcpy(ts.robot_id, o_.robot.c_str(), std::min(o_.robot.size(), sizeof(ts.robot_id) - 1));
    ts.stamp_ns = dds::monotonicNs();
    ts.phase = phase;
    ts.fingers = static_cast<std::uint8_t>(config_.fingers.size());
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
    while (!arrivals_ns_.empty() && arrivals_ns_.front() < ts.stamp_ns - 1'000'000'000) {
      arrivals_ns_.pop_front();
    }
    ts.frame_rate_hz = static_cast<double>(arrivals_ns_.size());  // frames in the last second
    const dds::LatencyFigures applied = dds::latencyFigures(lastOf(apply_latency_ns_));
    ts.received_to_applied = {applied.p50_us, applied.p99_us, applied.max_us};
    std::vector<std::int64_t> ik_recent;
    for (const double v : lastOf(ik_s_)) {
      ik_recent.push_back(static_cast<std::int64_t>(v * 1e9));
    }
    const dds::LatencyFigures ik = dds::latencyFigures(ik_recent);
    ts.ik_per_frame = {ik.p50_us, ik.p99_us, ik.max_us};
    if (failure_kind != nullptr) {
      std::strncpy(ts.failure, failure_kind, sizeof(ts.failure) - 1);
    }
    try {
      status_writer_->write(ts);
    } catch (const std::runtime_error& e) {
      std::cerr << "skillsynth teleop: TeleopStatus not written (" << e.what() << ")\n";
      status_writer_.reset();
    }
    last_teleop_status_ns_ = ts.stamp_ns;
  }

  /// Frames to setpoints until --duration, --idle-exit, Ctrl-C or a failure.
  void stream() {
    tp::TeleopCounters& counters = mapper_->counters();
    const std::int64_t t_start = dds::monotonicNs();
    std::int64_t last_packet_ns = 0;
    std::int64_t last_progress_ns = t_start;
    std::optional<std::uint32_t> last_frame;
    std::uint64_t last_capture_us = 0;
    std::vector<std::uint8_t> bytes;
    tp::MarkerPacket packet;
    std::string error;
    while (!dds::interrupted() && !failure_) {
      const std::int64_t t = dds::monotonicNs();
      if (o_.duration_s > 0.0 && t - t_start > static_cast<std::int64_t>(o_.duration_s * 1e9)) {
        break;
      }
      if (!last_frame && t - t_start > wait_.count()) {
        std::cerr << "skillsynth teleop: no marker packet on " << address_ << ":"
                  << receiver_->port() << " within " << o_.wait_s << " s\n";
        failure_ = dds::StreamFailure{"no_mocap", "no marker packet within --wait"};
        break;
      }
      if (last_frame && o_.idle_exit_s > 0.0 &&
          t - last_packet_ns > static_cast<std::int64_t>(o_.idle_exit_s * 1e9)) {
        break;
      }
      const auto timeout = std::chrono::nanoseconds(
          last_frame ? static_cast<std::int64_t>(1.5 * period_s_ * 1e9) : 100'000'000);
      std::int64_t received_ns = 0;
      if (receiver_->receive(timeout, bytes, received_ns)) {
        if (!tp::decodeMarkerPacket(bytes, packet, error)) {
          ++counters.bad_packets;
          continue;
        }
        if (last_frame && packet.frame <= *last_frame) {
          ++counters.late_frames;
          continue;
        }
        if (!last_frame && o_.enable) {
          failure_ = enableNow();
          if (failure_) {
            break;
          }
          // The baseline for rejections and HOLD: the status after the enable.
          const auto after =
              dds::waitForStatus(*status_reader_, o_.robot, std::chrono::milliseconds(500));
          if (after) {
            watch_.emplace(*after);
          }
        }
        double dt_s = period_s_;
        if (last_frame) {
          const std::uint32_t gap = packet.frame - *last_frame;
          counters.lost_frames += gap - 1;
          if (packet.capture_us > last_capture_us) {
            const double per_frame =
                static_cast<double>(packet.capture_us - last_capture_us) * 1e-6 / gap;
            frame_dt_s_.push_back(per_frame);
            period_s_ = std::clamp(per_frame, 1e-3, 0.5);
            dt_s = per_frame * gap;
          }
        }
        last_frame = packet.frame;
        last_capture_us = packet.capture_us;
        last_packet_ns = received_ns;
        arrivals_ns_.push_back(received_ns);
        const std::vector<double>& q = mapper_->onFrame(packet, dt_s);
        ik_s_.push_back(mapper_->lastIkSeconds());
        publish(q, clock_.stampOf(packet.capture_us, received_ns));
        received_of_[sequence_] = received_ns;
        tape_->add(packet.frame, q);
      } else if (last_frame) {
        ++counters.timeouts;
        publish(mapper_->onMissingFrame(period_s_),
                clock_.stampAfter(static_cast<std::int64_t>(period_s_ * 1e9)));
      }
      poll(false);
      if (t - last_teleop_status_ns_ > 200'000'000) {
        publishTeleopStatus(
            last_frame ? skillsynth_proto_TELEOP_STREAMING : skillsynth_proto_TELEOP_WAITING,
            nullptr);
      }
      if (t - last_progress_ns > (tty_ ? 200'000'000 : 1'000'000'000)) {
        last_progress_ns = t;
        printProgress();
      }
    }
  }

  void printProgress() const {
    const tp::TeleopCounters& counters = mapper_->counters();
    std::fprintf(stderr,
                 "%steleop: frames %llu  %s  lost %llu late %llu timeouts %llu occluded %llu "
                 "jumps %llu unreachable %llu held %llu%s",
                 tty_ ? "\r" : "", static_cast<unsigned long long>(counters.frames),
                 dds::stateName(watch_->latest().safety_state),
                 static_cast<unsigned long long>(counters.lost_frames),
                 static_cast<unsigned long long>(counters.late_frames),
                 static_cast<unsigned long long>(counters.timeouts),
                 static_cast<unsigned long long>(counters.tip_occluded) +
                     static_cast<unsigned long long>(counters.base_occluded),
                 static_cast<unsigned long long>(counters.jumps),
                 static_cast<unsigned long long>(counters.unreachable),
                 static_cast<unsigned long long>(counters.held), tty_ ? "\033[K" : "\n");
  }

  /// The end: the hand holds, the last setpoints' application is read, the
  /// tape written and the session reported; the exit status.
  int finish() {
    const tp::TeleopCounters& counters = mapper_->counters();
    const bool was_interrupted = dds::interrupted() && !failure_;
    msg_.mode = skillsynth_proto_SETPOINT_MODE_HOLD;  // hold now, not after the watchdog
    msg_.sequence_number = ++sequence_;
    msg_.stamp_ns = clock_.stampAfter(static_cast<std::int64_t>(period_s_ * 1e9));
    writer_->write(msg_);
    // The last setpoints' application: a few cycles' state samples.
    const std::int64_t drain_until = dds::monotonicNs() + 300'000'000;
    while (dds::monotonicNs() < drain_until) {
      (void)state_reader_->wait(std::chrono::milliseconds(20));
      poll(true);
    }
    if (!failure_ && counters.setpoints_sent > 0) {
      failure_ = watch_->notFollowed();
    }
    const double tape_rate_hz = 1.0 / std::max(median(frame_dt_s_), 1e-3);
    if (!o_.record.empty() && tape_->rows() > 0) {
      host::writeRecording(o_.record,
                           tape_->recording(frame_dt_s_.empty() ? o_.rate_hz : tape_rate_hz,
                                            "skillsynth teleop: desired angles, one row per mocap "
                                            "frame (lost frames interpolated)"));
    }
    const dds::LatencyFigures latency = dds::latencyFigures(apply_latency_ns_);
    std::vector<std::int64_t> ik_ns;
    ik_ns.reserve(ik_s_.size());
    for (const double s : ik_s_) {
      ik_ns.push_back(static_cast<std::int64_t>(s * 1e9));
    }
    const dds::LatencyFigures ik = dds::latencyFigures(ik_ns);
    const char* result = failure_ ? "failed" : was_interrupted ? "interrupted" : "done";
    publishTeleopStatus(failure_ ? skillsynth_proto_TELEOP_FAILED : skillsynth_proto_TELEOP_DONE,
                        failure_ ? failure_->kind.c_str() : nullptr);
    std::fprintf(stderr,
                 "%steleop: %s after %llu frames, %llu setpoints; received -> applied p50 %.0f "
                 "p99 %.0f us (%zu); IK per frame p50 %.1f p99 %.1f us\n",
                 tty_ ? "\r\033[K" : "", result, static_cast<unsigned long long>(counters.frames),
                 static_cast<unsigned long long>(counters.setpoints_sent), latency.p50_us,
                 latency.p99_us, latency.count, ik.p50_us, ik.p99_us);
    if (failure_) {
      std::fprintf(stderr, "skillsynth teleop: %s\n", failure_->reason.c_str());
    }
    if (o_.json) {
      nlohmann::json j{{"result", result},
                       {"counters", counters.toJson()},
                       {"fingers", config_.fingers.size()},
                       {"received_to_applied", dds::toJson(latency)},
                       {"ik_per_frame", dds::toJson(ik)},
                       {"frame_rate_hz", frame_dt_s_.empty() ? 0.0 : tape_rate_hz},
                       {"setpoints_rejected", watch_->rejected()},
                       {"tape", o_.record.empty() ? nlohmann::json() : nlohmann::json(o_.record)},
                       {"tape_rows", tape_->rows()}};
      if (failure_) {
        j["failure"] = failure_->kind;
        j["reason"] = failure_->reason;
      }
      std::cout << j.dump() << "\n";
    }
    return failure_ ? kExitFailed : kExitOk;
  }

  static constexpr std::size_t kLiveFrames = 300;

  const TeleopOptions& o_;
  const tp::TeleopMapConfig config_;
  const host::kinematics::RobotKinematics robot_;
  const hal::RobotConfig hal_config_;
  const std::chrono::nanoseconds wait_;
  const bool tty_ = isatty(STDERR_FILENO) != 0;
  std::string address_;
  std::uint16_t port_ = 0;
  std::unique_ptr<tp::UdpReceiver> receiver_;
  std::optional<dds::Domain> domain_;
  std::optional<dds::Writer<dds::Setpoint>> writer_;
  std::optional<dds::Reader<dds::Status>> status_reader_;
  std::optional<dds::Reader<dds::State>> state_reader_;
  std::optional<dds::Writer<dds::TeleopStatus>> status_writer_;
  std::optional<dds::StreamWatch> watch_;
  std::vector<std::string> names_;
  std::unique_ptr<tp::TeleopMapper> mapper_;
  std::unique_ptr<tp::TapeRecorder> tape_;
  dds::Setpoint msg_{};
  std::uint64_t sequence_ = 0;
  tp::CaptureClock clock_;
  double period_s_ = 1.0 / o_.rate_hz;  ///< the stream's frame period, measured once it flows
  std::map<std::uint64_t, std::int64_t> received_of_;  ///< sequence -> packet received
  std::vector<std::int64_t> apply_latency_ns_;
  std::vector<double> ik_s_;
  std::vector<double> frame_dt_s_;
  std::deque<std::int64_t> arrivals_ns_;
  std::int64_t last_teleop_status_ns_ = 0;
  std::optional<dds::StreamFailure> failure_;
  std::vector<dds::Status> statuses_;
  std::vector<dds::State> states_;
};

int runTeleop(const TeleopOptions& o) {
  TeleopSession session(o);
  return session.run();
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
