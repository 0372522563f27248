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
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "calibrate_robot_stream.hpp"
#include "calibration_fit_json.hpp"
#include "command_registry.hpp"
#include "domain_options.hpp"
#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/host/calib/calibration_file.hpp"
#include "skillsynth/host/dds/domain.hpp"
#include "skillsynth/host/dds/interrupt.hpp"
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

namespace {

/// One calibration session: the plan checked before the first setpoint, then
/// each posture held, then the fit. One thread (the file's header).
class CaptureSession {
 public:
  /// Everything that can be refused is checked here, before the first
  /// setpoint; throws InputError naming the option or file.
  CaptureSession(const CaptureOptions& o, const calib::FitOptions& fit_options,
                 const std::string& output, bool json)
      : o_(o),
        fit_options_(fit_options),
        output_(output),
        json_(json),
        markers_(checkedMarkers(o, output)) {
    for (const auto& f : markers_.fingers) {
      if (std::find(fingers_.begin(), fingers_.end(), f.finger) != fingers_.end()) {
        throw InputError("--tip: finger '" + f.finger + "' given twice");
      }
      fingers_.push_back(f.finger);
      tip_ids_.push_back(f.tip_id);
    }
    robot_ = host::kinematics::loadRobotKinematics(o.description);
    const hal::RobotConfig hal_config = hal::loadRobotConfig(o.description);
    for (const auto& a : hal_config.actuators) {
      names_.push_back(a.name);
    }
    const std::vector<tp::JointLimit> limits = limitsOf(hal_config);
    const std::string source = o.postures.empty() ? "built-in postures" : o.postures;
    postures_ = o.postures.empty() ? tp::defaultCalibrationPostures()
                                   : tp::readCalibrationPostures(o.postures);
    q_of_.reserve(postures_.size());
    for (const auto& p : postures_) {
      q_of_.push_back(tp::postureVector(p, names_, limits, source));
    }
    const std::size_t pair_count = postures_.size() * fingers_.size();
    const std::size_t needed = fit_options.model == calib::FitModel::kAffine ? 4 : 3;
    if (pair_count < needed) {
      throw InputError("calibrate --capture: " + std::to_string(postures_.size()) +
                       " posture(s) x " + std::to_string(fingers_.size()) + " fingertip(s) give " +
                       std::to_string(pair_count) + " pairs; the " +
                       calib::modelName(fit_options.model) + " fit needs " +
                       std::to_string(needed) + " or more");
    }
    fk_ = std::make_unique<tp::FingertipKinematics>(robot_, fingers_, names_);
    tip_occluded_.assign(fingers_.size(), 0);
  }

  int run() {
    std::string address;
    std::uint16_t port = 0;
    tp::parseEndpoint(o_.markers.listen, "--listen", address, port);
    tp::UdpReceiver receiver(address, port);
    // The bound port, not --listen's text: with port 0 the system chose it.
    listening_ = address + ":" + std::to_string(receiver.port());
    dds::installInterruptHandler();
    if (!o_.no_robot) {
      try {
        robot_stream_ = std::make_unique<CaptureRobotStream>(o_, names_);
      } catch (const CaptureRobotStream::Failure& e) {
        return fail(e.what());
      }
    }
    std::cerr << "skillsynth calibrate: listening on " << listening_ << ", " << postures_.size()
              << " postures x " << fingers_.size() << " fingertips, "
              << (robot_stream_ ? "commanding the robot" : "not commanding the robot") << "\n";
    t_start_ = dds::monotonicNs();
    for (std::size_t k = 0; k < postures_.size(); ++k) {
      if (const std::optional<std::string> why = hold(k, receiver)) {
        return fail(*why);
      }
    }
    if (robot_stream_) {
      robot_stream_->finish();
    }
    return fitAndReport();
  }

 private:
  static MarkerBindings checkedMarkers(const CaptureOptions& o, const std::string& output) {
    if (output.empty()) {
      throw InputError("calibrate: --capture needs -o calib.yaml");
    }
    if (o.enable && o.robot.empty()) {
      throw InputError("--enable needs --robot ID (the controller refuses an enable to any robot)");
    }
    if (o.no_robot && o.enable) {
      throw InputError("--enable and --no-robot exclude each other");
    }
    return resolveMarkers(o.markers);
  }

  /// The session ends: the robot holds, the reason is said (and printed as
  /// JSON with --json).
  int fail(const std::string& why) {
    if (robot_stream_) {
      robot_stream_->finish();
    }
    std::fprintf(stderr, "\nskillsynth calibrate: %s\n", why.c_str());
    if (json_) {
      std::cout << nlohmann::json{{"result", "failed"}, {"reason", why}}.dump() << "\n";
    }
    return kExitFailed;
  }

  enum class Phase { kWaitEnter, kSettle, kHold };

  /// One posture's hold, as far as it has come.
  struct Hold {
    Phase phase = Phase::kWaitEnter;
    std::int64_t start_ns = 0;
    // The hold's clock runs from its first frame: an operator cannot hold a
    // posture still for a camera whose stream has not reached us yet (a
    // stream that starts late, or stops, is reported as such).
    std::int64_t first_frame_ns = 0;
    std::int64_t last_progress_ns = 0;
    bool left_previous = false;
    std::uint64_t occluded = 0;
    std::vector<std::uint64_t> occluded_now;
  };

  /// Commands posture k and waits until the operator's fingertips are held
  /// still there; the reason the session fails otherwise.
  std::optional<std::string> hold(std::size_t k, tp::UdpReceiver& receiver) {
    const tp::CalibrationPosture& posture = postures_[k];
    const std::vector<Eigen::Vector3d> g = fk_->tipsMm(q_of_[k]);
    std::fprintf(stderr, "\nposture %zu/%zu '%s': %s.\n", k + 1, postures_.size(),
                 posture.name.c_str(), posture.say.c_str());
    std::fprintf(stderr, "  %s Shape your hand like it and hold still%s\n",
                 robot_stream_ ? "The robot shows it." : "",
                 o_.auto_start ? "." : "; press Enter when your hand is in place.");
    if (robot_stream_) {
      robot_stream_->moveTo(q_of_[k]);
    }
    Hold h;
    h.phase = o_.auto_start ? Phase::kSettle : Phase::kWaitEnter;
    h.left_previous = captured_.empty();
    h.occluded_now.assign(fingers_.size(), 0);
    tp::StillnessDetector still(fingers_.size(), o_.still);
    const std::int64_t posture_start_ns = dds::monotonicNs();
    const auto start_hold = [&](std::int64_t now) {
      h.phase = Phase::kHold;
      h.start_ns = now;
      h.first_frame_ns = 0;
      still.reset();
    };
    while (true) {
      if (dds::interrupted()) {
        return "interrupted at posture " + std::to_string(k + 1) + " '" + posture.name + "'";
      }
      const std::int64_t now = dds::monotonicNs();
      if (robot_stream_) {
        try {
          robot_stream_->tick(now);
        } catch (const CaptureRobotStream::Failure& e) {
          robot_stream_.reset();  // the controller is not following: no HOLD setpoint of ours
          return std::string(e.what()) + " (at posture " + std::to_string(k + 1) + " '" +
                 posture.name + "')";
        }
      }
      if (!last_frame_ && now - t_start_ > static_cast<std::int64_t>(o_.wait_s * 1e9)) {
        return "no marker packet on " + listening_ + " within " + fmt(o_.wait_s) + " s (--wait)";
      }
      if (h.phase == Phase::kWaitEnter) {
        const int r = pollEnter();
        if (r < 0) {
          return "standard input closed before posture " + std::to_string(k + 1) +
                 " was started (--auto: an unattended session)";
        }
        if (r > 0) {
          start_hold(now);
        }
      } else if (h.phase == Phase::kSettle) {
        const std::int64_t ready = (robot_stream_ ? robot_stream_->moveEndNs() : posture_start_ns) +
                                   static_cast<std::int64_t>(o_.settle_s * 1e9);
        if (now >= ready) {
          start_hold(now);
        }
      }
      const std::int64_t hold_clock_ns = h.first_frame_ns != 0 ? h.first_frame_ns : h.start_ns;
      // Before the first packet of the session, --wait is the limit.
      if (h.phase == Phase::kHold && last_frame_ &&
          now - hold_clock_ns > static_cast<std::int64_t>(o_.timeout_s * 1e9)) {
        return holdTimeout(k, h, still, now);
      }
      // Packets: wait at most until the next setpoint is due.
      std::int64_t received_ns = 0;
      if (!receiver.receive(std::chrono::nanoseconds(robot_stream_ ? 10'000'000 : 50'000'000),
                            bytes_, received_ns)) {
        continue;
      }
      const std::optional<tp::HandFingertips> tips = nextFrame(received_ns);
      if (!tips) {
        continue;
      }
      for (std::size_t f = 0; f < fingers_.size(); ++f) {
        if (!tips->tips_mm[f] && h.phase == Phase::kHold) {
          ++h.occluded_now[f];
          ++h.occluded;
        }
      }
      if (h.phase != Phase::kHold) {
        continue;
      }
      if (h.first_frame_ns == 0) {
        h.first_frame_ns = received_ns;
      }
      still.add(tips->tips_mm);
      if (!h.left_previous && still.frames() > 0) {
        // The hold must be this posture's, not the last one's still held.
        const std::vector<Eigen::Vector3d> m = still.mean();
        for (std::size_t f = 0; f < fingers_.size(); ++f) {
          h.left_previous = h.left_previous ||
                            (m[f] - captured_.back().h_mm[f]).norm() > 3.0 * o_.still.spread_mm;
        }
      }
      if (still.still() && h.left_previous) {
        capture(posture, g, still, static_cast<double>(received_ns - h.first_frame_ns) * 1e-9,
                h.occluded);
        return std::nullopt;
      }
      if (received_ns - h.last_progress_ns > (tty_ ? 100'000'000 : 1'000'000'000)) {
        h.last_progress_ns = received_ns;
        printProgress(k, h, still, *tips);
      }
    }
  }

  /// The packet just received as fingertips in the hand frame, counted;
  /// nothing for a bad, late or repeated packet.
  std::optional<tp::HandFingertips> nextFrame(std::int64_t received_ns) {
    if (!tp::decodeMarkerPacket(bytes_, packet_, decode_error_)) {
      ++bad_packets_;
      return std::nullopt;
    }
    if (last_frame_ && packet_.frame <= *last_frame_) {
      return std::nullopt;  // late or repeated: its successor was used
    }
    last_frame_ = packet_.frame;
    last_packet_ns_ = received_ns;
    ++frames_;
    tp::HandFingertips tips = tp::fingertipsInHandFrame(packet_, markers_.base_ids, tip_ids_);
    if (!tips.hand_frame) {
      ++base_occluded_;
    }
    for (std::size_t f = 0; f < fingers_.size(); ++f) {
      if (!tips.tips_mm[f]) {
        ++tip_occluded_[f];
      }
    }
    return tips;
  }

  /// Why posture k's hold timed out: the stream stopped, a fingertip stayed
  /// occluded, the hand stayed at the previous posture, or it never held still.
  std::string holdTimeout(std::size_t k, const Hold& h, const tp::StillnessDetector& still,
                          std::int64_t now) const {
    std::ostringstream why;
    why.precision(3);
    why << "posture " << k + 1 << " '" << postures_[k].name << "': ";
    if (now - last_packet_ns_ > 1'000'000'000) {  // a stream that stopped
      why << "no marker packets for " << static_cast<double>(now - last_packet_ns_) * 1e-9 << " s";
    } else if (still.frames() < o_.still.window_frames) {
      why << "the fingertips were not all seen for " << o_.still.window_frames << " frames within "
          << o_.timeout_s << " s (occluded:";
      for (std::size_t f = 0; f < fingers_.size(); ++f) {
        if (h.occluded_now[f] > 0) {
          why << " " << fingers_[f] << " " << h.occluded_now[f] << " frames";
        }
      }
      why << ")";
    } else if (!h.left_previous) {
      why << "the fingertips did not leave posture " << k << " '" << postures_[k - 1].name
          << "' within " << o_.timeout_s << " s";
    } else {
      why << "the fingertips did not hold still within " << o_.timeout_s << " s (spread "
          << still.spreadMm() << " mm over the last " << still.frames() << " frames, --still-mm "
          << o_.still.spread_mm << ")";
    }
    return why.str();
  }

  void capture(const tp::CalibrationPosture& posture, const std::vector<Eigen::Vector3d>& g,
               const tp::StillnessDetector& still, double held_s, std::uint64_t occluded) {
    tp::CapturedPosture c;
    c.name = posture.name;
    c.h_mm = still.mean();
    c.g_mm = g;
    c.frames = still.frames();
    c.spread_mm = still.spreadMm();
    std::fprintf(stderr, "%s  captured '%s': %zu frames, spread %.2f mm, after %.1f s\n",
                 tty_ ? "\r\033[K" : "", posture.name.c_str(), c.frames, c.spread_mm, held_s);
    posture_report_.push_back({{"name", c.name},
                               {"frames", c.frames},
                               {"spread_mm", c.spread_mm},
                               {"seconds", held_s},
                               {"occluded_frames", occluded}});
    captured_.push_back(std::move(c));
  }

  void printProgress(std::size_t k, const Hold& h, const tp::StillnessDetector& still,
                     const tp::HandFingertips& tips) const {
    std::string missing;
    for (std::size_t f = 0; f < fingers_.size(); ++f) {
      if (!tips.tips_mm[f]) {
        missing += (missing.empty() ? "" : ",") + fingers_[f];
      }
    }
    if (!tips.hand_frame) {
      missing = "base markers";
    }
    std::fprintf(stderr, "%s  posture %zu/%zu: still %zu/%zu frames, spread %.1f mm%s%s%s%s",
                 tty_ ? "\r" : "", k + 1, postures_.size(), still.frames(), o_.still.window_frames,
                 still.spreadMm(), h.left_previous ? "" : ", still at the previous posture",
                 missing.empty() ? "" : ", occluded: ", missing.c_str(), tty_ ? "\033[K" : "\n");
  }

  /// Fits M to the captured pairs, prints the residuals and writes the
  /// calibration unless a pair is above --max-residual-mm.
  int fitAndReport() {
    const tp::CapturePairs pairs = tp::assemblePairs(captured_, fingers_);
    if (!o_.pairs_out.empty()) {
      base::writeFileAtomically(o_.pairs_out, tp::formatPairsCsv(captured_, fingers_));
    }
    calib::FitResult fit;
    try {
      fit = calib::fitCalibration(pairs.pairs.h_mm, pairs.pairs.g_mm, fit_options_);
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
      const bool over = fit.residuals_mm[i] > o_.max_residual_mm;
      if (over) {
        bad.push_back(pairs.labels[i]);
      }
      table << "  " << pairs.labels[i]
            << std::string(std::max<std::size_t>(1, 20 - pairs.labels[i].size()), ' ')
            << "residual " << fit.residuals_mm[i] << " mm"
            << (over ? "  <- above --max-residual-mm" : "") << "\n";
    }
    const bool good = bad.empty();
    if (good) {
      base::writeFileAtomically(
          output_,
          calib::formatCalibrationYaml(
              fit, "calibrate --capture (" + std::to_string(captured_.size()) + " postures" +
                       (o_.pairs_out.empty() ? "" : ", pairs in " + o_.pairs_out) + ")"));
    }
    std::ostream& text = json_ ? std::cerr : std::cout;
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
      text << "wrote " << output_ << "\n";
    } else {
      text << "BAD FIT: " << bad.size() << " pair(s) above " << o_.max_residual_mm << " mm; "
           << output_ << " not written (check the marker assignment and the postures, "
           << "or raise --max-residual-mm)\n";
    }
    if (json_) {
      nlohmann::json j = calibrationFitJson(fit);
      j["result"] = good ? "done" : "bad_fit";
      j["labels"] = pairs.labels;
      j["bad_pairs"] = bad;
      j["postures"] = posture_report_;
      j["frames"] = frames_;
      j["bad_packets"] = bad_packets_;
      j["base_occluded"] = base_occluded_;
      nlohmann::json occ;
      for (std::size_t f = 0; f < fingers_.size(); ++f) {
        occ[fingers_[f]] = tip_occluded_[f];
      }
      j["tip_occluded"] = occ;
      j["commanded_robot"] = !o_.no_robot;
      j["output"] = good ? nlohmann::json(output_) : nlohmann::json();
      if (!o_.pairs_out.empty()) {
        j["pairs_out"] = o_.pairs_out;
      }
      std::cout << j.dump() << "\n";
    }
    return good ? kExitOk : kExitFailed;
  }

  const CaptureOptions& o_;
  const calib::FitOptions& fit_options_;
  const std::string& output_;
  const bool json_;
  const bool tty_ = isatty(STDERR_FILENO) != 0;
  const MarkerBindings markers_;
  host::kinematics::RobotKinematics robot_;  ///< fk_ is built on it
  std::vector<std::string> fingers_;
  std::vector<std::uint32_t> tip_ids_;
  std::vector<std::string> names_;
  std::vector<tp::CalibrationPosture> postures_;
  std::vector<std::vector<double>> q_of_;  ///< each posture's joint vector
  std::unique_ptr<tp::FingertipKinematics> fk_;
  std::unique_ptr<CaptureRobotStream> robot_stream_;
  // The marker stream, over the whole session.
  std::int64_t t_start_ = 0;
  std::string listening_;  ///< ADDR:PORT bound
  std::vector<std::uint8_t> bytes_;
  tp::MarkerPacket packet_;
  std::string decode_error_;
  std::optional<std::uint32_t> last_frame_;
  std::int64_t last_packet_ns_ = 0;
  std::uint64_t frames_ = 0;
  std::uint64_t bad_packets_ = 0;
  std::uint64_t base_occluded_ = 0;
  std::vector<std::uint64_t> tip_occluded_;
  std::vector<tp::CapturedPosture> captured_;
  nlohmann::json posture_report_ = nlohmann::json::array();
};

}  // namespace

int runCapture(const CaptureOptions& o, const calib::FitOptions& fit_options,
               const std::string& output, bool json) {
  CaptureSession session(o, fit_options, output, json);
  return session.run();
}

}  // namespace skillsynth::cli
