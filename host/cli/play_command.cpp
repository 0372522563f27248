// `skillsynth play FILE.csv`: streams a recording to the controller as
// timestamped JointSetpoint samples, at the file's own rate (or --rate, then
// linearly interpolated), with a progress line on stderr. Ctrl-C stops
// cleanly: a last HOLD-mode setpoint tells the controller to hold at once
// instead of waiting for its setpoint watchdog.

#include <time.h>
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "skillsynth/hal/joint_types.hpp"
#include "skillsynth/host/dds/controller_client.hpp"
#include "skillsynth/host/dds/interrupt.hpp"
#include "skillsynth/host/dds/status_text.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/recording.hpp"

namespace skillsynth::cli {
namespace {

struct PlayOptions {
  std::string file;
  bool loop = false;
  double rate_hz = 0.0;  // 0: the file's own sample times
  double start_delay_s = 0.0;
  double wait_s = 3.0;
  std::uint32_t domain = 0;
  std::string robot;
  bool json = false;
};

void sleepUntil(std::int64_t t_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t_ns % 1'000'000'000);
  while (!host::dds::interrupted() &&
         clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

/// Column order of the setpoints: the controller's actuator order when it
/// announced names that cover the recording, the file's order otherwise.
std::vector<std::size_t> mapColumns(const PlayOptions& o,
                                    const std::vector<std::string>& file_joints,
                                    const std::optional<host::dds::Status>& status) {
  std::vector<std::size_t> order(file_joints.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    order[i] = i;
  }
  if (!status) {
    std::cerr << "skillsynth play: no controller status within " << o.wait_s
              << " s; sending the file's " << file_joints.size() << " columns in file order\n";
    return order;
  }
  const std::vector<std::string> names = host::dds::jointNamesOf(*status);
  std::vector<std::size_t> by_name;
  std::vector<std::string> missing;
  for (const std::string& name : names) {
    const auto it = std::find(file_joints.begin(), file_joints.end(), name);
    if (it == file_joints.end()) {
      missing.push_back(name);
    } else {
      by_name.push_back(static_cast<std::size_t>(it - file_joints.begin()));
    }
  }
  if (missing.empty()) {
    return by_name;
  }
  if (missing.size() == names.size() && names.size() == file_joints.size()) {
    std::cerr << "skillsynth play: the file's joint names match none of the controller's; "
                 "sending columns in file order\n";
    return order;
  }
  throw host::InputError(host::locate(
      o.file, 0,
      "no column for controller joint '" + missing.front() + "'" +
          (missing.size() > 1 ? " (and " + std::to_string(missing.size() - 1) + " more)"
                              : std::string())));
}

int runPlay(const PlayOptions& o) {
  const host::Recording rec = host::readRecording(o.file);  // InputError -> exit 2
  if (rec.jointCount() > hal::kMaxJoints) {
    throw host::InputError(host::locate(
        o.file, 0,
        std::to_string(rec.jointCount()) + " joints, at most " + std::to_string(hal::kMaxJoints)));
  }
  std::vector<std::string> file_joints;
  for (const std::string& c : rec.columns) {
    file_joints.push_back(host::jointName(c));
  }
  const Eigen::MatrixXd q_rad = host::valuesRad(rec);
  const std::size_t rows = rec.sampleCount();
  const double t_first = rec.t_s.front();
  const double span_s = rec.t_s.back() - t_first;
  const double mean_dt_s = rows > 1 ? span_s / static_cast<double>(rows - 1) : 1.0 / 30.0;
  const double loop_length_s = span_s + mean_dt_s;  // the wrap keeps the file's spacing

  host::dds::installInterruptHandler();
  const host::dds::Domain domain(o.domain);
  host::dds::Writer<host::dds::Setpoint> writer(domain);
  host::dds::Reader<host::dds::Status> status_reader(domain);
  const auto wait =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(o.wait_s));
  const auto status = host::dds::waitForStatus(status_reader, o.robot, wait);
  const std::vector<std::size_t> order = mapColumns(o, file_joints, status);
  // Best-effort samples written before the controller's reader matched are lost.
  if (!writer.waitForReaders(1, std::chrono::duration_cast<std::chrono::milliseconds>(wait))) {
    std::cerr << "skillsynth play: no setpoint reader matched yet; streaming anyway\n";
  }

  host::dds::Setpoint msg{};
  std::memcpy(msg.robot_id, o.robot.c_str(), std::min(o.robot.size(), sizeof(msg.robot_id) - 1));
  msg.joint_count = static_cast<std::uint32_t>(order.size());
  msg.mode = skillsynth_proto_SETPOINT_MODE_POSITION;
  // Sequences start at CLOCK_MONOTONIC in microseconds: a new `play` always
  // starts above any earlier stream's last sequence (streams run below 1 MHz),
  // so the controller's stale-sequence check accepts it.
  std::uint64_t sequence = static_cast<std::uint64_t>(host::dds::monotonicNs() / 1000);

  const auto fill = [&](double t_local_s) {
    // Linear interpolation of the recording at t_first + t_local_s.
    const double t = t_first + std::clamp(t_local_s, 0.0, span_s);
    const auto it = std::upper_bound(rec.t_s.begin(), rec.t_s.end(), t);
    const std::size_t hi =
        std::min<std::size_t>(static_cast<std::size_t>(it - rec.t_s.begin()), rows - 1);
    const std::size_t lo = hi == 0 ? 0 : hi - 1;
    const double dt = rec.t_s[hi] - rec.t_s[lo];
    const double a = dt > 0.0 ? std::clamp((t - rec.t_s[lo]) / dt, 0.0, 1.0) : 0.0;
    for (std::size_t j = 0; j < order.size(); ++j) {
      msg.position_rad[j] =
          (1.0 - a) * q_rad(static_cast<Eigen::Index>(lo), static_cast<Eigen::Index>(order[j])) +
          a * q_rad(static_cast<Eigen::Index>(hi), static_cast<Eigen::Index>(order[j]));
    }
  };

  const bool tty = isatty(STDERR_FILENO) != 0;
  const std::int64_t t0_ns =
      host::dds::monotonicNs() + static_cast<std::int64_t>(o.start_delay_s * 1e9);
  std::uint64_t sent = 0;
  std::uint64_t loops = 0;
  std::uint64_t passes = 0;  // passes through the file begun
  std::int64_t last_progress_ns = 0;
  for (std::uint64_t k = 0;; ++k) {
    // The k-th publication: its time (from t0) and its place in the recording.
    double t_rel_s = 0.0;
    double t_local_s = 0.0;
    if (o.rate_hz > 0.0) {
      t_rel_s = static_cast<double>(k) / o.rate_hz;
      loops = static_cast<std::uint64_t>(t_rel_s / loop_length_s);
      t_local_s = t_rel_s - static_cast<double>(loops) * loop_length_s;
      if (!o.loop && t_rel_s > span_s + 1e-9) {
        break;
      }
    } else {
      loops = k / rows;
      const std::size_t row = k % rows;
      if (!o.loop && loops > 0) {
        break;
      }
      t_local_s = rec.t_s[row] - t_first;
      t_rel_s = static_cast<double>(loops) * loop_length_s + t_local_s;
    }
    sleepUntil(t0_ns + static_cast<std::int64_t>(std::llround(t_rel_s * 1e9)));
    if (host::dds::interrupted()) {
      break;
    }
    fill(t_local_s);
    msg.sequence_number = ++sequence;
    msg.stamp_ns = host::dds::monotonicNs();
    writer.write(msg);
    ++sent;
    passes = loops + 1;
    // In place 5 times a second on a terminal; a line a second into a log.
    if (msg.stamp_ns - last_progress_ns > (tty ? 200'000'000 : 1'000'000'000)) {
      last_progress_ns = msg.stamp_ns;
      std::fprintf(stderr, "%splay %s: t %.2f / %.2f s  loop %llu  sent %llu%s", tty ? "\r" : "",
                   o.file.c_str(), t_local_s, span_s, static_cast<unsigned long long>(loops + 1),
                   static_cast<unsigned long long>(sent), tty ? "\033[K" : "\n");
    }
  }
  const bool was_interrupted = host::dds::interrupted();
  // Hold where we are: faster than the controller's watchdog and explicit.
  msg.mode = skillsynth_proto_SETPOINT_MODE_HOLD;
  msg.sequence_number = ++sequence;
  msg.stamp_ns = host::dds::monotonicNs();
  writer.write(msg);
  const double elapsed_s = static_cast<double>(host::dds::monotonicNs() - t0_ns) * 1e-9;
  std::fprintf(stderr, "%splay %s: %s after %llu setpoints, %.2f s\n", tty ? "\r\033[K" : "",
               o.file.c_str(), was_interrupted ? "interrupted" : "done",
               static_cast<unsigned long long>(sent), elapsed_s);
  if (o.json) {
    std::cout << nlohmann::json{{"file", o.file},
                                {"setpoints_sent", sent},
                                {"duration_s", elapsed_s},
                                {"loops", passes},
                                {"interrupted", was_interrupted},
                                {"joints", order.size()}}
                     .dump()
              << "\n";
  }
  return kExitOk;
}

const CommandRegistration kRegistration{
    "play", "stream a recording CSV to the controller as timestamped setpoints over DDS",
    [](CLI::App& sub) {
      auto o = std::make_shared<PlayOptions>();
      sub.add_option("file", o->file, "recording CSV (t, then <joint>_deg or <joint>_rad)")
          ->required();
      sub.add_flag("--loop", o->loop, "play again from the start until Ctrl-C");
      sub.add_option("--rate", o->rate_hz,
                     "publish at this rate, interpolating the file (default: the file's own rate)")
          ->check(CLI::PositiveNumber);
      sub.add_option("--start-delay", o->start_delay_s, "seconds to wait before the first setpoint")
          ->capture_default_str()
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--wait", o->wait_s, "seconds to wait for the controller to appear")
          ->capture_default_str()
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--domain", o->domain, "DDS domain id")->capture_default_str();
      sub.add_option("--robot", o->robot, "robot id (default: any controller)");
      sub.add_flag("--json", o->json, "print a JSON summary on stdout");
      return [o] { return runPlay(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
