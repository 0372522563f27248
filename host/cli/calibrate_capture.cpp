// The calibration session of the Gifu study on the live mocap stream: for
// each posture the robot is commanded to it (unless --no-robot), the operator
// is told to shape their hand like it and hold still, the session waits
// until every fingertip is still (stillness_detector.hpp) and has left the
// previous posture, and averages the hold: h (the operator's fingertips in
// their hand frame) against g (the robot's fingertips by forward kinematics
// of the commanded posture). Then it fits M (H M = G) as `calibrate --pairs`
// does, prints each pair's residual and writes the calibration, unless the
// fit is bad. One thread: the marker packets, the 50 Hz setpoint stream that
// keeps the controller's watchdog fed, and the operator's Enter.

#include "calibrate_capture.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "calibration_fit_json.hpp"
#include "command_registry.hpp"
#include "domain_options.hpp"
#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/host/calib/calibration_file.hpp"
#include "skillsynth/host/dds/controller_client.hpp"
#include "skillsynth/host/dds/interrupt.hpp"
#include "skillsynth/host/dds/status_text.hpp"
#include "skillsynth/host/dds/stream_watch.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/kinematics/kinematics_config.hpp"
#include "skillsynth/host/teleop/calibration_postures.hpp"
#include "skillsynth/host/teleop/capture_pairs.hpp"
#include "skillsynth/host/teleop/hand_fingertips.hpp"
#include "skillsynth/host/teleop/marker_packet.hpp"
#include "skillsynth/host/teleop/udp_socket.hpp"

namespace skillsynth::cli {
namespace {

namespace tp = host::teleop;
namespace dds = host::dds;
namespace calib = host::calib;
using host::InputError;

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

constexpr std::int64_t kSetpointPeriodNs = 20'000'000;  // 50 Hz: the 0.2 s watchdog sees 10

/// The robot side of the session: a setpoint stream to the controller.
class RobotStream {
 public:
  RobotStream(const CaptureOptions& o, const std::vector<std::string>& names)
      : o_(o),
        domain_(o.domain, o.security),
        writer_(domain_),
        status_reader_(domain_),
        state_reader_(domain_) {
    const auto wait = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(o.wait_s));
    const auto status = dds::waitForStatus(status_reader_, o.robot, wait);
    if (!status) {
      throw Failure("no controller status on domain " + std::to_string(o.domain) + " within " +
                    fmt(o.wait_s) + " s (--no-robot: calibrate without commanding the robot)");
    }
    if (status->safety_state == skillsynth_proto_SAFETY_STATE_FAULT ||
        status->safety_state == skillsynth_proto_SAFETY_STATE_ESTOP) {
      throw Failure(std::string("the controller is in ") + dds::stateName(status->safety_state) +
                    " (reset it first)");
    }
    if (dds::jointNamesOf(*status) != names) {
      throw Failure("the controller's joints are not " + o.description + "'s actuators");
    }
    std::optional<dds::State> now;
    const std::int64_t until = dds::monotonicNs() + wait.count();
    while (!now && dds::monotonicNs() < until) {
      (void)state_reader_.wait(std::chrono::milliseconds(50));
      now = state_reader_.takeLatest();
    }
    if (!now || now->joint_count != names.size()) {
      throw Failure("no joint state from the controller");
    }
    commanded_.assign(now->position_rad, now->position_rad + names.size());
    (void)writer_.waitForReaders(1, std::chrono::seconds(2));
    if (o.enable) {
      const dds::CommandResult r = dds::sendCommand(
          domain_, o.robot, skillsynth_proto_COMMAND_ENABLE, std::chrono::seconds(5));
      if (!r.accepted) {
        throw Failure("enable " +
                      (r.acknowledged ? "refused: " + r.reason : std::string("not acknowledged")));
      }
    }
    const auto after = dds::waitForStatus(status_reader_, o.robot, std::chrono::milliseconds(500));
    watch_.emplace(after ? *after : *status);
    if (watch_->latest().safety_state != skillsynth_proto_SAFETY_STATE_ENABLED) {
      std::cerr << "skillsynth calibrate: warning: the controller is "
                << dds::stateName(watch_->latest().safety_state)
                << ": the robot will not show the postures (--enable sends enable)\n";
    }
    std::memcpy(msg_.robot_id, o.robot.c_str(),
                std::min(o.robot.size(), sizeof(msg_.robot_id) - 1));
    msg_.joint_count = static_cast<std::uint32_t>(names.size());
    msg_.mode = skillsynth_proto_SETPOINT_MODE_POSITION;
    sequence_ = static_cast<std::uint64_t>(dds::monotonicNs() / 1000);
  }

  struct Failure : std::runtime_error {
    using std::runtime_error::runtime_error;
  };

  /// From where it is commanded now to `q` in a smooth move at most
  /// --speed rad/s on any joint.
  void moveTo(const std::vector<double>& q) {
    from_ = commanded_;
    to_ = q;
    double dq = 0.0;
    for (std::size_t j = 0; j < q.size(); ++j) {
      dq = std::max(dq, std::abs(q[j] - from_[j]));
    }
    // A smoothstep's peak speed is 1.5 x the mean.
    move_ns_ = static_cast<std::int64_t>(std::max(0.3, 1.5 * dq / o_.speed_rad_s) * 1e9);
    move_start_ns_ = dds::monotonicNs();
  }
  [[nodiscard]] bool moving(std::int64_t now) const {
    return !to_.empty() && now < move_start_ns_ + move_ns_;
  }
  [[nodiscard]] std::int64_t moveEndNs() const { return move_start_ns_ + move_ns_; }

  /// Sends the setpoint when one is due and reads the controller's status;
  /// throws Failure when the controller left the stream (FAULT, ESTOP, HOLD,
  /// a rejected setpoint).
  void tick(std::int64_t now) {
    if (!to_.empty()) {
      const double s = std::clamp(static_cast<double>(now - move_start_ns_) /
                                      static_cast<double>(std::max<std::int64_t>(move_ns_, 1)),
                                  0.0, 1.0);
      const double w = s * s * (3.0 - 2.0 * s);
      for (std::size_t j = 0; j < commanded_.size(); ++j) {
        commanded_[j] = from_[j] + w * (to_[j] - from_[j]);
      }
    }
    if (now - last_sent_ns_ >= kSetpointPeriodNs) {
      send(skillsynth_proto_SETPOINT_MODE_POSITION, now);
    }
    statuses_.clear();
    status_reader_.takeAll(statuses_);
    for (const auto& st : statuses_) {
      if (o_.robot.empty() || dds::robotIdOf(st.robot_id) == o_.robot) {
        if (const auto f = watch_->update(st)) {
          throw Failure("the controller left the stream: " + f->reason);
        }
      }
    }
    std::vector<dds::State> drop;
    state_reader_.takeAll(drop);
  }

  /// The end of the session: hold now, not after the watchdog.
  void finish() { send(skillsynth_proto_SETPOINT_MODE_HOLD, dds::monotonicNs()); }

 private:
  void send(std::uint8_t mode, std::int64_t now) {
    msg_.mode = mode;
    for (std::size_t j = 0; j < commanded_.size(); ++j) {
      msg_.position_rad[j] = commanded_[j];
    }
    msg_.sequence_number = ++sequence_;
    stamp_ns_ = std::max(now, stamp_ns_ + 1);  // strictly increasing, as the controller needs
    msg_.stamp_ns = stamp_ns_;
    writer_.write(msg_);
    last_sent_ns_ = now;
  }

  const CaptureOptions& o_;
  dds::Domain domain_;
  dds::Writer<dds::Setpoint> writer_;
  dds::Reader<dds::Status> status_reader_;
  dds::Reader<dds::State> state_reader_;
  std::optional<dds::StreamWatch> watch_;
  std::vector<dds::Status> statuses_;
  dds::Setpoint msg_{};
  std::uint64_t sequence_ = 0;
  std::int64_t stamp_ns_ = 0;
  std::int64_t last_sent_ns_ = 0;
  std::vector<double> commanded_, from_, to_;
  std::int64_t move_start_ns_ = 0;
  std::int64_t move_ns_ = 0;
};

std::vector<tp::JointLimit> limitsOf(const hal::RobotConfig& config) {
  std::vector<tp::JointLimit> out;
  for (const auto& a : config.actuators) {
    out.push_back(
        {a.limits.position_min_rad, a.limits.position_max_rad, a.limits.velocity_max_rad_s});
  }
  return out;
}

/// Reads a line from standard input when one is there: 1 a line, 0 none yet, -1 closed.
int pollEnter() {
  // A line already in std::cin's buffer (two Enters read at once) first.
  pollfd p{STDIN_FILENO, POLLIN, 0};
  if (std::cin.rdbuf()->in_avail() <= 0 && ::poll(&p, 1, 0) <= 0) {
    return 0;
  }
  std::string line;
  if (!std::getline(std::cin, line)) {
    return -1;
  }
  return 1;
}

}  // namespace

void addCaptureOptions(CLI::App& sub, CaptureOptions& o) {
  addMarkerOptions(sub, o.markers);
  // --tip is required for the session only: `calibrate --pairs` has none.
  sub.get_option("--tip")->required(false);
  sub.add_option("--description", o.description,
                 "robot description (kinematics for g, limits for the postures)")
      ->capture_default_str();
  sub.add_option("--postures", o.postures,
                 "YAML of the postures (name, say, joints in rad); default: the built-in four "
                 "(flat, spread, claw, grasp)");
  sub.add_option("--pairs-out", o.pairs_out,
                 "write the captured pairs here (the CSV `calibrate --pairs` reads)");
  sub.add_flag("--auto", o.auto_start,
               "unattended: start each posture's hold after --settle instead of on Enter");
  sub.add_flag("--no-robot", o.no_robot,
               "do not command the robot (the operator knows the postures); no DDS");
  addRobotOption(sub, o.robot);
  sub.add_flag("--enable", o.enable, "send enable (needs --robot) before the first posture");
  addDomainOptions(sub, o.domain, o.security);
  sub.add_option("--wait", o.wait_s, "seconds to wait for the controller and the first packet")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--timeout", o.timeout_s,
                 "seconds a posture may take to be held still, from its first marker frame, "
                 "before the session fails")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub.add_option("--settle", o.settle_s,
                 "--auto: seconds after the robot reached the posture before the hold counts")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--still-mm", o.still.spread_mm,
                 "still: every fingertip within this distance of its mean over the window")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub.add_option("--still-frames", o.still.window_frames,
                 "still: over this many frames with every fingertip seen (averaged for h)")
      ->capture_default_str()
      ->check(CLI::Range(2, 10000));
  sub.add_option("--speed", o.speed_rad_s, "the robot's joint speed between postures, rad/s")
      ->capture_default_str()
      ->check(CLI::Range(0.05, 5.0));
  sub.add_option("--max-residual-mm", o.max_residual_mm,
                 "a pair's fit residual above this is a bad fit: calib.yaml is not written")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
}

int runCapture(const CaptureOptions& o, const calib::FitOptions& fit_options,
               const std::string& output, bool json) {
  // Everything that can be refused is checked before the first setpoint.
  if (output.empty()) {
    throw InputError("calibrate: --capture needs -o calib.yaml");
  }
  if (o.enable && o.robot.empty()) {
    throw InputError("--enable needs --robot ID (the controller refuses an enable to any robot)");
  }
  if (o.no_robot && o.enable) {
    throw InputError("--enable and --no-robot exclude each other");
  }
  const MarkerBindings markers = resolveMarkers(o.markers);
  std::vector<std::string> fingers;
  std::vector<std::uint32_t> tip_ids;
  for (const auto& f : markers.fingers) {
    if (std::find(fingers.begin(), fingers.end(), f.finger) != fingers.end()) {
      throw InputError("--tip: finger '" + f.finger + "' given twice");
    }
    fingers.push_back(f.finger);
    tip_ids.push_back(f.tip_id);
  }
  const auto robot = host::kinematics::loadRobotKinematics(o.description);
  const hal::RobotConfig hal_config = hal::loadRobotConfig(o.description);
  std::vector<std::string> names;
  for (const auto& a : hal_config.actuators) {
    names.push_back(a.name);
  }
  const std::vector<tp::JointLimit> limits = limitsOf(hal_config);
  const std::string source = o.postures.empty() ? "built-in postures" : o.postures;
  const std::vector<tp::CalibrationPosture> postures =
      o.postures.empty() ? tp::defaultCalibrationPostures()
                         : tp::readCalibrationPostures(o.postures);
  std::vector<std::vector<double>> q_of;
  q_of.reserve(postures.size());
  for (const auto& p : postures) {
    q_of.push_back(tp::postureVector(p, names, limits, source));
  }
  const std::size_t pair_count = postures.size() * fingers.size();
  const std::size_t needed = fit_options.model == calib::FitModel::kAffine ? 4 : 3;
  if (pair_count < needed) {
    throw InputError("calibrate --capture: " + std::to_string(postures.size()) + " posture(s) x " +
                     std::to_string(fingers.size()) + " fingertip(s) give " +
                     std::to_string(pair_count) + " pairs; the " +
                     calib::modelName(fit_options.model) + " fit needs " + std::to_string(needed) +
                     " or more");
  }
  const tp::FingertipKinematics fk(robot, fingers, names);
  std::string address;
  std::uint16_t port = 0;
  tp::parseEndpoint(o.markers.listen, "--listen", address, port);
  tp::UdpReceiver receiver(address, port);
  dds::installInterruptHandler();

  std::unique_ptr<RobotStream> robot_stream;
  const auto fail = [&](const std::string& why) {
    if (robot_stream) {
      robot_stream->finish();
    }
    std::fprintf(stderr, "\nskillsynth calibrate: %s\n", why.c_str());
    if (json) {
      std::cout << nlohmann::json{{"result", "failed"}, {"reason", why}}.dump() << "\n";
    }
    return kExitFailed;
  };
  if (!o.no_robot) {
    try {
      robot_stream = std::make_unique<RobotStream>(o, names);
    } catch (const RobotStream::Failure& e) {
      return fail(e.what());
    }
  }
  std::cerr << "skillsynth calibrate: listening on " << address << ":" << receiver.port() << ", "
            << postures.size() << " postures x " << fingers.size() << " fingertips, "
            << (robot_stream ? "commanding the robot" : "not commanding the robot") << "\n";

  const bool tty = isatty(STDERR_FILENO) != 0;
  std::vector<std::uint8_t> bytes;
  tp::MarkerPacket packet;
  std::string decode_error;
  std::optional<std::uint32_t> last_frame;
  std::uint64_t frames = 0, bad_packets = 0, base_occluded = 0;
  std::vector<std::uint64_t> tip_occluded(fingers.size(), 0);
  std::vector<tp::CapturedPosture> captured;
  nlohmann::json posture_report = nlohmann::json::array();
  const std::int64_t t_start = dds::monotonicNs();
  std::int64_t last_packet_ns = 0;

  for (std::size_t k = 0; k < postures.size(); ++k) {
    const tp::CalibrationPosture& posture = postures[k];
    const std::vector<Eigen::Vector3d> g = fk.tipsMm(q_of[k]);
    std::fprintf(stderr, "\nposture %zu/%zu '%s': %s.\n", k + 1, postures.size(),
                 posture.name.c_str(), posture.say.c_str());
    std::fprintf(stderr, "  %s Shape your hand like it and hold still%s\n",
                 robot_stream ? "The robot shows it." : "",
                 o.auto_start ? "." : "; press Enter when your hand is in place.");
    if (robot_stream) {
      robot_stream->moveTo(q_of[k]);
    }
    enum class Phase {
      kWaitEnter,
      kSettle,
      kHold
    } phase = o.auto_start ? Phase::kSettle : Phase::kWaitEnter;
    tp::StillnessDetector still(fingers.size(), o.still);
    std::int64_t hold_start_ns = 0;
    // The hold's clock runs from its first frame: an operator cannot hold a
    // posture still for a camera whose stream has not reached us yet (a
    // stream that starts late, or stops, is reported as such below).
    std::int64_t hold_first_frame_ns = 0;
    std::int64_t last_progress_ns = 0;
    bool left_previous = captured.empty();
    const std::int64_t posture_start_ns = dds::monotonicNs();
    std::uint64_t posture_occluded = 0;
    std::vector<std::uint64_t> occluded_now(fingers.size(), 0);
    while (true) {
      if (dds::interrupted()) {
        return fail("interrupted at posture " + std::to_string(k + 1) + " '" + posture.name + "'");
      }
      const std::int64_t now = dds::monotonicNs();
      if (robot_stream) {
        try {
          robot_stream->tick(now);
        } catch (const RobotStream::Failure& e) {
          robot_stream.reset();  // the controller is not following: no HOLD setpoint of ours
          return fail(std::string(e.what()) + " (at posture " + std::to_string(k + 1) + " '" +
                      posture.name + "')");
        }
      }
      if (!last_frame && now - t_start > static_cast<std::int64_t>(o.wait_s * 1e9)) {
        return fail("no marker packet on " + o.markers.listen + " within " + fmt(o.wait_s) +
                    " s (--wait)");
      }
      if (phase == Phase::kWaitEnter) {
        const int r = pollEnter();
        if (r < 0) {
          return fail("standard input closed before posture " + std::to_string(k + 1) +
                      " was started (--auto: an unattended session)");
        }
        if (r > 0) {
          phase = Phase::kHold;
          hold_start_ns = now;
          hold_first_frame_ns = 0;
          still.reset();
        }
      } else if (phase == Phase::kSettle) {
        const std::int64_t ready = (robot_stream ? robot_stream->moveEndNs() : posture_start_ns) +
                                   static_cast<std::int64_t>(o.settle_s * 1e9);
        if (now >= ready) {
          phase = Phase::kHold;
          hold_start_ns = now;
          hold_first_frame_ns = 0;
          still.reset();
        }
      }
      const std::int64_t hold_clock_ns =
          hold_first_frame_ns != 0 ? hold_first_frame_ns : hold_start_ns;
      // Before the first packet of the session, --wait is the limit.
      if (phase == Phase::kHold && last_frame &&
          now - hold_clock_ns > static_cast<std::int64_t>(o.timeout_s * 1e9)) {
        std::ostringstream why;
        why.precision(3);
        why << "posture " << k + 1 << " '" << posture.name << "': ";
        if (now - last_packet_ns > 1'000'000'000) {  // a stream that stopped
          why << "no marker packets for " << static_cast<double>(now - last_packet_ns) * 1e-9
              << " s";
        } else if (still.frames() < o.still.window_frames) {
          why << "the fingertips were not all seen for " << o.still.window_frames
              << " frames within " << o.timeout_s << " s (occluded:";
          for (std::size_t f = 0; f < fingers.size(); ++f) {
            if (occluded_now[f] > 0) {
              why << " " << fingers[f] << " " << occluded_now[f] << " frames";
            }
          }
          why << ")";
        } else if (!left_previous) {
          why << "the fingertips did not leave posture " << k << " '" << postures[k - 1].name
              << "' within " << o.timeout_s << " s";
        } else {
          why << "the fingertips did not hold still within " << o.timeout_s << " s (spread "
              << still.spreadMm() << " mm over the last " << still.frames()
              << " frames, --still-mm " << o.still.spread_mm << ")";
        }
        return fail(why.str());
      }
      // Packets: wait at most until the next setpoint is due.
      std::int64_t received_ns = 0;
      if (!receiver.receive(std::chrono::nanoseconds(robot_stream ? 10'000'000 : 50'000'000), bytes,
                            received_ns)) {
        continue;
      }
      if (!tp::decodeMarkerPacket(bytes, packet, decode_error)) {
        ++bad_packets;
        continue;
      }
      if (last_frame && packet.frame <= *last_frame) {
        continue;  // late or repeated: its successor was used
      }
      last_frame = packet.frame;
      last_packet_ns = received_ns;
      ++frames;
      const tp::HandFingertips tips = tp::fingertipsInHandFrame(packet, markers.base_ids, tip_ids);
      if (!tips.hand_frame) {
        ++base_occluded;
      }
      for (std::size_t f = 0; f < fingers.size(); ++f) {
        if (!tips.tips_mm[f]) {
          ++tip_occluded[f];
          if (phase == Phase::kHold) {
            ++occluded_now[f];
            ++posture_occluded;
          }
        }
      }
      if (phase != Phase::kHold) {
        continue;
      }
      if (hold_first_frame_ns == 0) {
        hold_first_frame_ns = received_ns;
      }
      still.add(tips.tips_mm);
      if (!left_previous && still.frames() > 0) {
        // The hold must be this posture's, not the last one's still held.
        const std::vector<Eigen::Vector3d> m = still.mean();
        for (std::size_t f = 0; f < fingers.size(); ++f) {
          left_previous =
              left_previous || (m[f] - captured.back().h_mm[f]).norm() > 3.0 * o.still.spread_mm;
        }
      }
      if (still.still() && left_previous) {
        tp::CapturedPosture c;
        c.name = posture.name;
        c.h_mm = still.mean();
        c.g_mm = g;
        c.frames = still.frames();
        c.spread_mm = still.spreadMm();
        const double held_s = static_cast<double>(received_ns - hold_first_frame_ns) * 1e-9;
        std::fprintf(stderr, "%s  captured '%s': %zu frames, spread %.2f mm, after %.1f s\n",
                     tty ? "\r\033[K" : "", posture.name.c_str(), c.frames, c.spread_mm, held_s);
        posture_report.push_back({{"name", c.name},
                                  {"frames", c.frames},
                                  {"spread_mm", c.spread_mm},
                                  {"seconds", held_s},
                                  {"occluded_frames", posture_occluded}});
        captured.push_back(std::move(c));
        break;
      }
      if (received_ns - last_progress_ns > (tty ? 100'000'000 : 1'000'000'000)) {
        last_progress_ns = received_ns;
        std::string missing;
        for (std::size_t f = 0; f < fingers.size(); ++f) {
          if (!tips.tips_mm[f]) {
            missing += (missing.empty() ? "" : ",") + fingers[f];
          }
        }
        if (!tips.hand_frame) {
          missing = "base markers";
        }
        std::fprintf(stderr, "%s  posture %zu/%zu: still %zu/%zu frames, spread %.1f mm%s%s%s%s",
                     tty ? "\r" : "", k + 1, postures.size(), still.frames(), o.still.window_frames,
                     still.spreadMm(), left_previous ? "" : ", still at the previous posture",
                     missing.empty() ? "" : ", occluded: ", missing.c_str(), tty ? "\033[K" : "\n");
      }
    }
  }
  if (robot_stream) {
    robot_stream->finish();
  }

  const tp::CapturePairs pairs = tp::assemblePairs(captured, fingers);
  if (!o.pairs_out.empty()) {
    base::writeFileAtomically(o.pairs_out, tp::formatPairsCsv(captured, fingers));
  }
  calib::FitResult fit;
  try {
    fit = calib::fitCalibration(pairs.pairs.h_mm, pairs.pairs.g_mm, fit_options);
  } catch (const calib::DegenerateSetError& e) {
    std::string where;
    for (const std::size_t row : e.rows()) {
      where += (where.empty() ? " (" : ", ") + pairs.labels.at(row);
    }
    return fail(std::string("the captured points cannot be fitted: ") + e.what() +
                (where.empty() ? "" : where + ")"));
  }
  for (const auto& w : fit.warnings) {
    std::cerr << "skillsynth calibrate: warning: " << w << "\n";
  }
  std::vector<std::string> bad;
  std::ostringstream table;
  table.setf(std::ios::fixed);
  table.precision(2);
  for (std::size_t i = 0; i < fit.residuals_mm.size(); ++i) {
    const bool over = fit.residuals_mm[i] > o.max_residual_mm;
    if (over) {
      bad.push_back(pairs.labels[i]);
    }
    table << "  " << pairs.labels[i]
          << std::string(std::max<std::size_t>(1, 20 - pairs.labels[i].size()), ' ') << "residual "
          << fit.residuals_mm[i] << " mm" << (over ? "  <- above --max-residual-mm" : "") << "\n";
  }
  const bool good = bad.empty();
  if (good) {
    base::writeFileAtomically(
        output, calib::formatCalibrationYaml(
                    fit, "calibrate --capture (" + std::to_string(captured.size()) + " postures" +
                             (o.pairs_out.empty() ? "" : ", pairs in " + o.pairs_out) + ")"));
  }
  std::ostream& text = json ? std::cerr : std::cout;
  text << "\nmodel " << calib::modelName(fit.model) << ", " << fit.residuals_mm.size()
       << " pairs captured\nM ([g 1] = [h 1] M, mm):\n"
       << fit.m << "\n";
  if (fit.model == calib::FitModel::kRigid) {
    text << "scale " << fit.scale << "\n";
  }
  text << "RMS " << fit.rms_mm << " mm, max " << fit.max_mm << " mm, cond(H) " << fit.condition_h
       << "\n"
       << table.str();
  if (good) {
    text << "wrote " << output << "\n";
  } else {
    text << "BAD FIT: " << bad.size() << " pair(s) above " << o.max_residual_mm << " mm; " << output
         << " not written (check the marker assignment and the postures, "
         << "or raise --max-residual-mm)\n";
  }
  if (json) {
    nlohmann::json j = calibrationFitJson(fit);
    j["result"] = good ? "done" : "bad_fit";
    j["labels"] = pairs.labels;
    j["bad_pairs"] = bad;
    j["postures"] = posture_report;
    j["frames"] = frames;
    j["bad_packets"] = bad_packets;
    j["base_occluded"] = base_occluded;
    nlohmann::json occ;
    for (std::size_t f = 0; f < fingers.size(); ++f) {
      occ[fingers[f]] = tip_occluded[f];
    }
    j["tip_occluded"] = occ;
    j["commanded_robot"] = !o.no_robot;
    j["output"] = good ? nlohmann::json(output) : nlohmann::json();
    if (!o.pairs_out.empty()) {
      j["pairs_out"] = o.pairs_out;
    }
    std::cout << j.dump() << "\n";
  }
  return good ? kExitOk : kExitFailed;
}

}  // namespace skillsynth::cli
