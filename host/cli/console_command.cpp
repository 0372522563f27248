// `skillsynth console`: the operator's web page (issue 17). A civetweb server
// in this process serves the page (compiled in) and a WebSocket; a DDS
// thread keeps the controller's newest JointState and ControllerStatus, a
// broadcaster sends every browser a snapshot 20 times a second, and while
// one browser holds the control its sliders become a rate-limited setpoint
// stream. `skillsynth teleop`'s counters (TeleopStatus) are shown when a
// teleop session runs. Commands go through the host DDS client (`sendCommand`, as
// `skillsynth command`); the RT side is unchanged. Bound to 127.0.0.1 unless
// --bind names another address, which also needs --token.

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <functional>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "command_registry.hpp"
#include "domain_options.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/host/console/control_arbiter.hpp"
#include "skillsynth/host/console/slider_stream.hpp"
#include "skillsynth/host/console/tape_session.hpp"
#include "skillsynth/host/console/web_server.hpp"
#include "skillsynth/host/dds/controller_client.hpp"
#include "skillsynth/host/dds/interrupt.hpp"
#include "skillsynth/host/dds/status_text.hpp"
#include "skillsynth/host/dds/teleop_status.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/recording.hpp"

namespace skillsynth::cli {
namespace {

namespace dds = host::dds;
namespace hc = host::console;
using host::InputError;

struct ConsoleOptions {
  std::uint16_t port = 8080;
  std::string bind = "127.0.0.1";
  std::string token;
  std::uint32_t domain = 0;
  std::string security;
  std::string robot;
  std::string description = "config/gifu_hand.yaml";
  double slider_rate_rad_s = 0.5;
  double duration_s = 0.0;
};

/// Runs `work` on a thread of its own and waits: civetweb's worker threads
/// have small stacks, and prepare's fit (Eigen) overflowed one (SIGSEGV).
/// Its exception comes out here.
void onOwnStack(const std::function<void()>& work) {
  std::exception_ptr error;
  std::thread t([&] {
    try {
      work();
    } catch (...) {
      error = std::current_exception();
    }
  });
  t.join();
  if (error) {
    std::rethrow_exception(error);
  }
}

bool isLoopback(const std::string& address) {
  return address == "127.0.0.1" || address == "localhost" || address.rfind("127.", 0) == 0;
}

std::vector<double> toVector(const double* v, std::uint32_t n) {
  std::vector<double> out(v, v + n);
  for (double& x : out) {
    if (!std::isfinite(x)) {
      x = 0.0;  // JSON has no NaN; the page shows the state's own flags
    }
  }
  return out;
}

class Console {
 public:
  explicit Console(const ConsoleOptions& o)
      : o_(o),
        domain_(o.domain, o.security),
        status_reader_(domain_),
        state_reader_(domain_),
        writer_(domain_) {
    // Teleop's counters; a secure host whose permissions do not grant the
    // topic shows the controller alone.
    try {
      teleop_reader_.emplace(domain_);
    } catch (const std::runtime_error& e) {
      std::cerr << "skillsynth console: no teleop counters (" << e.what() << ")\n";
    }
  }

  std::string hello(std::uint64_t client) {
    const std::lock_guard<std::mutex> lock(mutex_);
    return nlohmann::json{{"type", "hello"},
                          {"client", client},
                          {"robot", robotId()},
                          {"joints", names_},
                          {"limits", limitsJson()}}
        .dump();
  }

  std::string message(std::uint64_t client, const std::string& text) {
    const nlohmann::json m = nlohmann::json::parse(text, nullptr, false);
    if (!m.is_object() || !m.contains("op") || !m["op"].is_string()) {
      return reply("?", false, "not a JSON object with an op");
    }
    const std::string op = m["op"];
    if (op == "take") {
      std::unique_lock<std::mutex> lock(mutex_);
      if (!arbiter_.take(client)) {
        return reply(op, false,
                     "client " + std::to_string(arbiter_.owner()) + " holds the control");
      }
      if (!streaming_) {
        if (!latest_state_) {
          arbiter_.release(client);
          return reply(op, false, "no joint state from the controller yet");
        }
        slider_->reset(toVector(latest_state_->position_rad, latest_state_->joint_count));
        streaming_ = true;
      }
      return reply(op, true, "");
    }
    if (op == "release") {
      std::unique_lock<std::mutex> lock(mutex_);
      const bool ok = arbiter_.release(client);
      if (ok) {
        stop_stream_ = true;
        stop_tape_ = true;
      }
      return reply(op, ok, ok ? "" : "this browser does not hold the control");
    }
    if (op == "slider") {
      std::unique_lock<std::mutex> lock(mutex_);
      if (!arbiter_.holds(client)) {
        return reply(op, false, "take the control first (only its holder steers)");
      }
      if (!m.contains("joint") || !m["joint"].is_number_unsigned() || !m.contains("rad") ||
          !m["rad"].is_number() || !slider_->setTarget(m["joint"], m["rad"].get<double>())) {
        return reply(op, false, "slider: joint index and a finite rad expected");
      }
      return {};  // sliders move often: no reply
    }
    if (op.rfind("tape_", 0) == 0) {
      return tapeMessage(client, op, m);
    }
    if (op == "command") {
      const std::string kind_name = m.value("kind", "");
      const auto kind = dds::commandKindFromName(kind_name);
      if (!kind) {
        return reply(op, false, "unknown command '" + kind_name + "'");
      }
      std::string robot;
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        if (!arbiter_.mayCommand(client, kind_name)) {
          return reply(op, false, "take the control first (only estop is open to every browser)");
        }
        robot = robotId();
      }
      const auto t0 = std::chrono::steady_clock::now();
      const dds::CommandResult r =
          dds::sendCommand(domain_, robot, *kind, std::chrono::milliseconds(2000));
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      nlohmann::json j = nlohmann::json::parse(reply(
          op, r.accepted, r.accepted ? "" : (r.acknowledged ? r.reason : "not acknowledged")));
      j["kind"] = kind_name;
      j["ack_ms"] = ms;
      return j.dump();
    }
    return reply(op, false, "unknown op");
  }

  void closed(std::uint64_t client) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (arbiter_.release(client)) {
      stop_stream_ = true;  // the holder went away: its stream ends, the hand holds
      stop_tape_ = true;
    }
  }

  /// Waits for the controller (names, limits); false when none answered.
  bool connect(std::chrono::seconds wait) {
    const auto status = dds::waitForStatus(status_reader_, o_.robot, wait);
    if (!status) {
      return false;
    }
    latest_status_ = status;
    names_ = dds::jointNamesOf(*status);
    // Without the description the sliders span +-pi and tapes are checked
    // by the controller alone.
    std::optional<hal::RobotConfig> robot;
    try {
      robot = hal::loadRobotConfig(o_.description);
    } catch (const std::exception& e) {
      std::cerr << "skillsynth console: " << e.what() << "; sliders span +-pi\n";
    }
    std::vector<double> lo(names_.size(), -M_PI);
    std::vector<double> hi(names_.size(), M_PI);
    for (std::size_t j = 0; robot && j < names_.size(); ++j) {
      for (const auto& a : robot->actuators) {
        if (a.name == names_[j]) {
          lo[j] = a.limits.position_min_rad;
          hi[j] = a.limits.position_max_rad;
        }
      }
    }
    min_ = lo;
    max_ = hi;
    tape_ = std::make_unique<hc::TapeSession>(names_, robot);
    slider_ = std::make_unique<hc::SliderStream>(lo, hi, o_.slider_rate_rad_s);
    return true;
  }

  /// The DDS side: newest state and status, and the slider stream, until stopped.
  void runDds(const std::atomic<bool>& stop) {
    std::vector<dds::State> states;
    std::vector<dds::Status> statuses;
    std::vector<dds::TeleopStatus> teleop;
    dds::Setpoint msg{};
    std::memcpy(msg.robot_id, o_.robot.c_str(),
                std::min(o_.robot.size(), sizeof(msg.robot_id) - 1));
    std::uint64_t sequence = static_cast<std::uint64_t>(dds::monotonicNs() / 1000);
    std::int64_t next_ns = dds::monotonicNs();
    constexpr std::int64_t kStreamPeriodNs = 20'000'000;  // 50 Hz
    while (!stop.load()) {
      (void)state_reader_.wait(std::chrono::milliseconds(5));
      states.clear();
      state_reader_.takeAll(states);
      statuses.clear();
      status_reader_.takeAll(statuses);
      teleop.clear();
      if (teleop_reader_) {
        teleop_reader_->takeAll(teleop);
      }
      const std::int64_t now = dds::monotonicNs();
      std::optional<std::vector<double>> send;
      bool send_hold = false;
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        for (const auto& s : states) {
          if (o_.robot.empty() || dds::robotIdOf(s.robot_id) == o_.robot) {
            latest_state_ = s;
          }
        }
        for (const auto& s : statuses) {
          if (o_.robot.empty() || dds::robotIdOf(s.robot_id) == o_.robot) {
            latest_status_ = s;
          }
        }
        for (const auto& s : teleop) {
          const std::string id = dds::robotIdOf(s.robot_id);
          if (o_.robot.empty() || id.empty() || id == o_.robot) {
            latest_teleop_ = s;
            latest_teleop_ns_ = now;
          }
        }
        if (stop_stream_) {
          stop_stream_ = false;
          if (streaming_) {
            streaming_ = false;
            send_hold = true;
          }
        }
        if (stop_tape_) {
          stop_tape_ = false;
          if (playing_) {
            playing_ = false;
            send_hold = true;
          }
        }
        if (streaming_ && now >= next_ns) {
          send = slider_->step(static_cast<double>(kStreamPeriodNs) * 1e-9);
          next_ns = now + kStreamPeriodNs;
        }
        if (playing_ && lead_in_ && now >= next_ns) {
          // To the tape's first posture at the sliders' rate first: a tape
          // starting elsewhere would otherwise ask for a jump the
          // controller faults on (velocity_limit).
          send = lead_->step(static_cast<double>(kStreamPeriodNs) * 1e-9);
          next_ns = now + kStreamPeriodNs;
          if (lead_->current() == lead_->target()) {
            lead_in_ = false;
            play_start_ns_ = now;
            play_next_ = 0;
          }
        } else if (playing_ && !lead_in_) {
          // One setpoint per tape sample, on the tape's own clock.
          const double rate = tape_->rateHz();
          const auto due =
              static_cast<std::uint64_t>(static_cast<double>(now - play_start_ns_) * 1e-9 * rate);
          if (due >= play_next_) {
            const std::size_t n = tape_->samples();
            if (!tape_->loops() && due >= n) {
              playing_ = false;
              send_hold = true;  // the end of the tape: the hand holds there
            } else {
              play_next_ = due + 1;
              send = tape_->sample(static_cast<std::size_t>(due % n), play_held_);
              play_sample_ = due;
            }
          }
        }
      }
      if (send || send_hold) {
        msg.joint_count = static_cast<std::uint32_t>(names_.size());
        msg.mode = send_hold ? skillsynth_proto_SETPOINT_MODE_HOLD
                             : skillsynth_proto_SETPOINT_MODE_POSITION;
        if (send) {
          for (std::size_t j = 0; j < send->size() && j < names_.size(); ++j) {
            msg.position_rad[j] = (*send)[j];
          }
        }
        msg.sequence_number = ++sequence;
        msg.stamp_ns = now;
        writer_.write(msg);
        ++setpoints_sent_;
      }
    }
  }

  std::string snapshot() {
    const std::lock_guard<std::mutex> lock(mutex_);
    nlohmann::json tape = tape_ ? tape_->summary() : nlohmann::json::object();
    tape["playing"] = playing_;
    tape["lead_in"] = playing_ && lead_in_;
    if (playing_ && !lead_in_ && tape_->samples() > 0) {
      tape["sample"] = play_sample_ % tape_->samples();
      tape["played_s"] = static_cast<double>(play_sample_) / tape_->rateHz();
    }
    nlohmann::json j{{"type", "snapshot"},
                     {"owner", arbiter_.owner()},
                     {"streaming", streaming_},
                     {"setpoints_sent", setpoints_sent_}};
    if (latest_state_) {
      const dds::State& s = *latest_state_;
      j["t"] = static_cast<double>(s.stamp_ns) * 1e-9;
      j["cycle"] = s.cycle;
      j["state"] = dds::stateName(s.safety_state);
      j["position"] = toVector(s.position_rad, s.joint_count);
      j["reference"] = toVector(s.reference_rad, s.joint_count);
      j["current"] = toVector(s.current_a, s.joint_count);
      if (s.setpoint_applied_ns != 0 && s.setpoint_stamp_ns != 0) {
        j["setpoint_latency_us"] =
            static_cast<double>(s.setpoint_applied_ns - s.setpoint_stamp_ns) * 1e-3;
      }
    }
    if (latest_status_) {
      j["status"] = dds::statusToJson(*latest_status_);
      if (!latest_state_) {
        j["state"] = dds::stateName(latest_status_->safety_state);
      }
    }
    if (streaming_) {
      j["slider_target"] = slider_->target();
    }
    if (latest_teleop_) {
      j["teleop"] = dds::teleopStatusToJson(*latest_teleop_);
      // Teleop streaming (it reports 5 times a second) owns the setpoint
      // stream: the page says so instead of "nobody steers". Judged by when
      // this host received the report (the two hosts' clocks differ).
      if (latest_teleop_->phase == skillsynth_proto_TELEOP_STREAMING &&
          dds::monotonicNs() - latest_teleop_ns_ < 1'000'000'000) {
        j["stream_owner"] = "teleop";
      }
    }
    j["tape"] = std::move(tape);
    return j.dump();
  }

 private:
  /// tape_load (path on the host, or an uploaded `csv` text with its
  /// `name`), tape_prepare (prepare's options), tape_plot, tape_play and
  /// tape_stop. Loading, preparing and playing change what the hand does
  /// next: only the browser holding the control may; every browser may
  /// fetch the plot.
  std::string tapeMessage(std::uint64_t client, const std::string& op, const nlohmann::json& m) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (op == "tape_plot") {
      nlohmann::json j = nlohmann::json::parse(reply(op, true, ""));
      j["plot"] = tape_->plot(600);
      return j.dump();
    }
    if (!arbiter_.holds(client)) {
      return reply(op, false, "take the control first (only its holder loads and plays tapes)");
    }
    if (op == "tape_load" || op == "tape_prepare") {
      if (playing_) {
        return reply(op, false, "a tape is playing; stop it first");
      }
      if (tape_busy_) {
        return reply(op, false, "a tape is being loaded or prepared");
      }
      // Parsing and preparing take a while on a loaded machine: on a copy,
      // without the lock, so the DDS side keeps streaming the sliders (a
      // stalled stream puts the controller in HOLD after 0.2 s).
      tape_busy_ = true;
      hc::TapeSession next = *tape_;
      lock.unlock();
      std::string error;
      try {
        if (op == "tape_load") {
          if (m.contains("csv") && m["csv"].is_string()) {
            const std::string name = m.value("name", std::string("upload.csv"));
            const std::string text = m["csv"];
            onOwnStack([&] {
              std::istringstream in(text);
              next.load(host::parseRecording(in, name), name);
            });
          } else if (m.contains("path") && m["path"].is_string()) {
            const std::string path = m["path"];
            onOwnStack([&] { next.load(host::readRecording(path), path); });
          } else {
            error = "tape_load: a path or an uploaded csv expected";
          }
        } else {
          hc::TapeOptions t;
          t.speedup = m.value("speedup", 1.0);
          t.smooth = m.value("smooth", true);
          t.kicks = m.value("kicks", true);
          t.loop = m.value("loop", false);
          onOwnStack([&] { next.prepare(t); });
        }
      } catch (const std::exception& e) {
        error = e.what();  // InputError: file and line
      }
      lock.lock();
      tape_busy_ = false;
      if (error.empty() && !arbiter_.holds(client)) {
        error = "the control was released meanwhile";
      }
      if (error.empty() && playing_) {
        error = "a tape started playing meanwhile";
      }
      if (!error.empty()) {
        return reply(op, false, error);
      }
      *tape_ = std::move(next);
      return reply(op, true, "");
    }
    if (op == "tape_play") {
      if (tape_busy_) {
        return reply(op, false, "a tape is being loaded or prepared");
      }
      if (!tape_->prepared()) {
        return reply(op, false, "prepare the tape first");
      }
      if (!latest_state_ || latest_state_->safety_state != skillsynth_proto_SAFETY_STATE_ENABLED) {
        return reply(op, false, "enable the controller first");
      }
      play_held_ = toVector(latest_state_->position_rad, latest_state_->joint_count);
      // From the reference in force (where the sliders or the hold left the
      // hand) to the tape's first sample, then the tape.
      lead_ = std::make_unique<hc::SliderStream>(min_, max_, o_.slider_rate_rad_s);
      lead_->reset(streaming_ ? slider_->current()
                              : toVector(latest_state_->reference_rad, latest_state_->joint_count));
      const std::vector<double> first = tape_->sample(0, play_held_);
      for (std::size_t j = 0; j < first.size(); ++j) {
        (void)lead_->setTarget(j, first[j]);
      }
      streaming_ = false;  // the tape replaces the sliders' stream (no HOLD between)
      playing_ = true;
      lead_in_ = true;
      play_next_ = 0;
      play_sample_ = 0;
      return reply(op, true, "");
    }
    if (op == "tape_stop") {
      stop_tape_ = true;
      return reply(op, true, "");
    }
    return reply(op, false, "unknown op");
  }

  std::string robotId() const {
    if (!o_.robot.empty()) {
      return o_.robot;
    }
    return latest_status_ ? dds::robotIdOf(latest_status_->robot_id) : std::string();
  }
  nlohmann::json limitsJson() const {
    nlohmann::json l = nlohmann::json::array();
    for (std::size_t j = 0; j < min_.size(); ++j) {
      l.push_back({min_[j], max_[j]});
    }
    return l;
  }
  static std::string reply(const std::string& op, bool ok, const std::string& reason) {
    nlohmann::json j{{"type", "reply"}, {"op", op}, {"ok", ok}};
    if (!reason.empty()) {
      j["reason"] = reason;
    }
    return j.dump();
  }

  ConsoleOptions o_;
  dds::Domain domain_;
  dds::Reader<dds::Status> status_reader_;
  dds::Reader<dds::State> state_reader_;
  dds::Writer<dds::Setpoint> writer_;
  std::optional<dds::Reader<dds::TeleopStatus>> teleop_reader_;
  std::mutex mutex_;
  hc::ControlArbiter arbiter_;
  std::unique_ptr<hc::SliderStream> slider_;
  std::vector<std::string> names_;
  std::vector<double> min_;
  std::vector<double> max_;
  std::optional<dds::State> latest_state_;
  std::optional<dds::Status> latest_status_;
  std::optional<dds::TeleopStatus> latest_teleop_;
  std::int64_t latest_teleop_ns_ = 0;  ///< when latest_teleop_ was received (this host)
  bool streaming_ = false;
  bool stop_stream_ = false;
  std::unique_ptr<hc::TapeSession> tape_;
  bool playing_ = false;
  bool tape_busy_ = false;
  bool lead_in_ = false;
  std::unique_ptr<hc::SliderStream> lead_;
  bool stop_tape_ = false;
  std::int64_t play_start_ns_ = 0;
  std::uint64_t play_next_ = 0;
  std::uint64_t play_sample_ = 0;
  std::vector<double> play_held_;
  std::uint64_t setpoints_sent_ = 0;
};

int runConsole(const ConsoleOptions& o) {
  if (!isLoopback(o.bind) && o.token.size() < 16) {
    throw InputError("--bind " + o.bind +
                     ": an address other than loopback needs --token (16 characters or more)");
  }
  dds::installInterruptHandler();
  Console console(o);
  if (!console.connect(std::chrono::seconds(10))) {
    std::cerr << "skillsynth console: no controller status on domain " << o.domain
              << " within 10 s\n";
    return kExitFailed;
  }
  hc::WebServerOptions web;
  web.bind_address = o.bind == "localhost" ? "127.0.0.1" : o.bind;
  web.port = o.port;
  web.token = o.token;
  hc::WebServer server(
      web, {[&](std::uint64_t c) { return console.hello(c); },
            [&](std::uint64_t c, const std::string& t) { return console.message(c, t); },
            [&](std::uint64_t c) { console.closed(c); }});
  std::cerr << "skillsynth console: http://" << web.bind_address << ":" << server.port() << "/"
            << (o.token.empty() ? "" : "?token=...") << " (domain " << o.domain << ")\n";
  std::atomic<bool> stop{false};
  std::thread dds_thread([&] { console.runDds(stop); });
  const auto t0 = std::chrono::steady_clock::now();
  while (!dds::interrupted()) {
    if (o.duration_s > 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >
            o.duration_s) {
      break;
    }
    server.broadcast(console.snapshot());
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the page's 20 Hz
  }
  stop.store(true);
  dds_thread.join();
  return kExitOk;
}

const CommandRegistration kRegistration{
    "console",
    "the operator's web page: live joint and current plots, state and counters, enable / hold / "
    "reset / estop, manual joint sliders (one browser steers, every browser watches)",
    [](CLI::App& sub) {
      auto o = std::make_shared<ConsoleOptions>();
      sub.add_option("--port", o->port, "HTTP port")->capture_default_str();
      sub.add_option("--bind", o->bind,
                     "address to listen on; anything but loopback also needs --token")
          ->capture_default_str();
      sub.add_option("--token", o->token,
                     "secret the page and its socket need (?token=...); required off loopback");
      addDomainOptions(sub, o->domain, o->security);
      addRobotOption(sub, o->robot, "robot id (default: the first controller seen)");
      sub.add_option("--description", o->description, "robot description (slider limits)")
          ->capture_default_str();
      sub.add_option("--slider-rate", o->slider_rate_rad_s,
                     "fastest a slider moves its joint, rad/s")
          ->capture_default_str()
          ->check(CLI::Range(0.01, 5.0));
      sub.add_option("--duration", o->duration_s, "stop after S seconds (0: until Ctrl-C)")
          ->check(CLI::NonNegativeNumber);
      return [o] { return runConsole(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
