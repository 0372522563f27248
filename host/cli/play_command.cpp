// `skillsynth play FILE.csv`: streams a recording to the controller as
// timestamped JointSetpoint samples, at the file's own rate (or --rate, then
// linearly interpolated), with a progress line on stderr. Ctrl-C stops
// cleanly: a last HOLD-mode setpoint tells the controller to hold at once
// instead of waiting for its setpoint watchdog.
//
// Issue 9: the whole file and its joint names are checked before the first
// sample is sent (exit 2, nothing sent); the controller's status is watched
// while streaming and play stops with exit 1 and the reason on FAULT, ESTOP,
// HOLD or any rejected setpoint; the progress line carries the tracking error.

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
#include "domain_options.hpp"
#include "skillsynth/hal/joint_types.hpp"
#include "skillsynth/host/dds/controller_client.hpp"
#include "skillsynth/host/dds/interrupt.hpp"
#include "skillsynth/host/dds/state_stats.hpp"
#include "skillsynth/host/dds/status_text.hpp"
#include "skillsynth/host/dds/stream_watch.hpp"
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
  std::string security;
  std::string robot;
  bool file_order = false;
  bool hold_missing = false;
  bool json = false;
};

/// Where each setpoint entry comes from: a file column, or (-1) held at the
/// joint's position when streaming started.
struct ColumnPlan {
  std::vector<int> source;
  std::vector<std::string> held;  ///< names of the held joints
};

void sleepUntil(std::int64_t t_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t_ns % 1'000'000'000);
  while (!host::dds::interrupted() &&
         clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

/// Setpoint entries in the controller's actuator order, each from the file
/// column of the same name. A file column the controller lacks, or a
/// controller joint the file lacks (unless held), is bad input: the stream
/// would drive the wrong joints. --file-order takes the columns as they are.
ColumnPlan planColumns(const PlayOptions& o, const std::vector<std::string>& file_joints,
                       const std::optional<host::dds::Status>& status) {
  ColumnPlan plan;
  if (o.file_order) {
    const std::size_t want = status ? host::dds::jointNamesOf(*status).size() : file_joints.size();
    if (want != file_joints.size()) {
      throw host::InputError(
          host::locate(o.file, 0,
                       std::to_string(file_joints.size()) +
                           " joint columns for --file-order, the controller has " +
                           std::to_string(want) + " actuators"));
    }
    for (std::size_t i = 0; i < file_joints.size(); ++i) {
      plan.source.push_back(static_cast<int>(i));
    }
    return plan;
  }
  const std::vector<std::string> names = host::dds::jointNamesOf(*status);
  for (std::size_t i = 0; i < file_joints.size(); ++i) {
    if (std::find(names.begin(), names.end(), file_joints[i]) == names.end()) {
      std::string list;
      for (const std::string& n : names) {
        list += (list.empty() ? "" : ", ") + n;
      }
      throw host::InputError(host::locate(o.file, 0,
                                          "column " + std::to_string(i + 2) + " ('" +
                                              file_joints[i] +
                                              "') is not a joint of the controller (" + list +
                                              "); --file-order sends the columns as they are"));
    }
  }
  std::vector<std::string> missing;
  for (const std::string& name : names) {
    const auto it = std::find(file_joints.begin(), file_joints.end(), name);
    if (it == file_joints.end()) {
      missing.push_back(name);
      plan.source.push_back(-1);
      plan.held.push_back(name);
    } else {
      plan.source.push_back(static_cast<int>(it - file_joints.begin()));
    }
  }
  if (!missing.empty() && !o.hold_missing) {
    throw host::InputError(host::locate(
        o.file, 0,
        "no column for controller joint '" + missing.front() + "'" +
            (missing.size() > 1 ? " (and " + std::to_string(missing.size() - 1) + " more)"
                                : std::string()) +
            "; --hold-missing holds the joints the file lacks where they are"));
  }
  return plan;
}

using host::dds::stateName;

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
  // readRecording refused a malformed file with its line (NaN, a short row, a
  // time going back); here the values play needs: each angle in one turn.
  const Eigen::MatrixXd q_rad = host::valuesRad(rec);
  for (Eigen::Index i = 0; i < q_rad.rows(); ++i) {
    for (Eigen::Index j = 0; j < q_rad.cols(); ++j) {
      if (std::abs(q_rad(i, j)) > 2.0 * M_PI) {
        throw host::InputError(host::locate(
            o.file, rec.sample_lines.empty() ? 0 : rec.sample_lines[static_cast<std::size_t>(i)],
            "column '" + rec.columns[static_cast<std::size_t>(j)] +
                "': more than one turn from 0; is the unit right?"));
      }
    }
  }
  const std::size_t rows = rec.sampleCount();
  const double t_first = rec.t_s.front();
  const double span_s = rec.t_s.back() - t_first;
  const double mean_dt_s = rows > 1 ? span_s / static_cast<double>(rows - 1) : 1.0 / 30.0;
  const double loop_length_s = span_s + mean_dt_s;  // the wrap keeps the file's spacing

  host::dds::installInterruptHandler();
  const host::dds::Domain domain(o.domain, o.security);
  host::dds::Writer<host::dds::Setpoint> writer(domain);
  host::dds::Reader<host::dds::Status> status_reader(domain);
  host::dds::Reader<host::dds::State> state_reader(domain);
  const auto wait =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(o.wait_s));
  const auto status = host::dds::waitForStatus(status_reader, o.robot, wait);
  if (!status && !o.file_order) {
    std::cerr << "skillsynth play: no controller status within " << o.wait_s
              << " s, so no joint names to match the file's against; nothing sent "
                 "(--file-order streams the columns as they are)\n";
    return kExitFailed;
  }
  const ColumnPlan plan = planColumns(o, file_joints, status);
  if (status && (status->safety_state == skillsynth_proto_SAFETY_STATE_FAULT ||
                 status->safety_state == skillsynth_proto_SAFETY_STATE_ESTOP)) {
    std::cerr << "skillsynth play: the controller is in " << stateName(status->safety_state)
              << " (reset it first); nothing sent\n";
    return kExitFailed;
  }
  // Held joints stay where they are now: the newest measured position.
  std::vector<double> held_rad(plan.source.size(), 0.0);
  if (!plan.held.empty()) {
    const std::optional<host::dds::State> now =
        host::dds::waitForState(state_reader, o.robot, wait);
    if (!now || now->joint_count != plan.source.size()) {
      std::cerr << "skillsynth play: no joint state to hold " << plan.held.size()
                << " joint(s) at; nothing sent\n";
      return kExitFailed;
    }
    for (std::size_t j = 0; j < plan.source.size(); ++j) {
      held_rad[j] = now->position_rad[j];
    }
    std::cerr << "skillsynth play: holding " << plan.held.size() << " joint(s) the file lacks:";
    for (const std::string& h : plan.held) {
      std::cerr << " " << h;
    }
    std::cerr << "\n";
  }
  // Best-effort samples written before the controller's reader matched are lost.
  if (!writer.waitForReaders(1, std::chrono::duration_cast<std::chrono::milliseconds>(wait))) {
    std::cerr << "skillsynth play: no setpoint reader matched yet; streaming anyway\n";
  }
  std::optional<host::dds::StreamWatch> watch;
  if (status) {
    watch.emplace(*status);
  }
  const std::uint64_t received_before = status ? status->setpoints_received : 0;
  std::optional<host::dds::StreamFailure> failure;
  host::dds::StateStats tracking;
  std::vector<host::dds::Status> statuses;
  std::vector<host::dds::State> states;
  const auto poll = [&](bool ended) {
    statuses.clear();
    status_reader.takeAll(statuses);
    for (const auto& st : statuses) {
      if (watch && (o.robot.empty() || host::dds::robotIdOf(st.robot_id) == o.robot)) {
        const auto f = ended ? watch->updateAfterEnd(st) : watch->update(st);
        if (f && !failure) {
          failure = f;
        }
      }
    }
    states.clear();
    state_reader.takeAll(states);
    for (const auto& st : states) {
      if (o.robot.empty() || host::dds::robotIdOf(st.robot_id) == o.robot) {
        tracking.add(st);
      }
    }
  };

  host::dds::Setpoint msg{};
  std::memcpy(msg.robot_id, o.robot.c_str(), std::min(o.robot.size(), sizeof(msg.robot_id) - 1));
  msg.joint_count = static_cast<std::uint32_t>(plan.source.size());
  msg.mode = skillsynth_proto_SETPOINT_MODE_POSITION;
  // Sequences start at CLOCK_MONOTONIC in microseconds: a new `play` always
  // starts above any earlier stream's last sequence (streams run below 1 MHz),
  // so the controller's stale-sequence check accepts it.
  std::uint64_t sequence = static_cast<std::uint64_t>(host::dds::monotonicNs() / 1000);
  // The k-th publication (k from 0) carries first_sequence + k, the closing
  // HOLD first_sequence + sent: what matches the state stream's
  // setpoint_sequence to a row of the file.
  const std::uint64_t first_sequence = sequence + 1;

  const auto fill = [&](double t_local_s) {
    // Linear interpolation of the recording at t_first + t_local_s.
    const double t = t_first + std::clamp(t_local_s, 0.0, span_s);
    const auto it = std::upper_bound(rec.t_s.begin(), rec.t_s.end(), t);
    const std::size_t hi =
        std::min<std::size_t>(static_cast<std::size_t>(it - rec.t_s.begin()), rows - 1);
    const std::size_t lo = hi == 0 ? 0 : hi - 1;
    const double dt = rec.t_s[hi] - rec.t_s[lo];
    const double a = dt > 0.0 ? std::clamp((t - rec.t_s[lo]) / dt, 0.0, 1.0) : 0.0;
    for (std::size_t j = 0; j < plan.source.size(); ++j) {
      const int c = plan.source[j];
      msg.position_rad[j] = c < 0 ? held_rad[j]
                                  : (1.0 - a) * q_rad(static_cast<Eigen::Index>(lo), c) +
                                        a * q_rad(static_cast<Eigen::Index>(hi), c);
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
    poll(false);
    if (host::dds::interrupted() || failure) {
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
      std::fprintf(
          stderr,
          "%splay %s: t %.2f / %.2f s  loop %llu  sent %llu  %s  tracking rms %.3f max "
          "%.3f deg  rejected %llu%s",
          tty ? "\r" : "", o.file.c_str(), t_local_s, span_s,
          static_cast<unsigned long long>(loops) + 1, static_cast<unsigned long long>(sent),
          watch ? stateName(watch->latest().safety_state) : "no status",
          tracking.trackingRmsRad() * 180.0 / M_PI, tracking.trackingMaxRad() * 180.0 / M_PI,
          static_cast<unsigned long long>(watch ? watch->rejected() : 0), tty ? "\033[K" : "\n");
    }
  }
  const bool was_interrupted = host::dds::interrupted() && !failure;
  // Hold where we are: faster than the controller's watchdog and explicit.
  msg.mode = skillsynth_proto_SETPOINT_MODE_HOLD;
  msg.sequence_number = ++sequence;
  msg.stamp_ns = host::dds::monotonicNs();
  writer.write(msg);
  const double elapsed_s = static_cast<double>(host::dds::monotonicNs() - t0_ns) * 1e-9;
  // The last samples' fate: wait (bounded) for a status that counts every
  // setpoint sent, so a rejection of the final ones is not missed.
  if (watch && !failure) {
    const std::int64_t until = host::dds::monotonicNs() + 1'000'000'000;
    while (host::dds::monotonicNs() < until &&
           watch->latest().setpoints_received < received_before + sent + 1) {
      (void)status_reader.wait(std::chrono::milliseconds(50));
      poll(true);
    }
    poll(true);
    if (!failure && sent > 0) {
      failure = watch->notFollowed();
    }
  }
  const char* result = failure ? "failed" : was_interrupted ? "interrupted" : "done";
  std::fprintf(stderr,
               "%splay %s: %s after %llu setpoints, %.2f s; tracking rms %.3f max %.3f deg\n",
               tty ? "\r\033[K" : "", o.file.c_str(), result, static_cast<unsigned long long>(sent),
               elapsed_s, tracking.trackingRmsRad() * 180.0 / M_PI,
               tracking.trackingMaxRad() * 180.0 / M_PI);
  if (failure) {
    std::fprintf(stderr, "skillsynth play: %s\n", failure->reason.c_str());
  }
  if (o.json) {
    nlohmann::json j{{"file", o.file},
                     {"result", result},
                     {"setpoints_sent", sent},
                     {"first_sequence", first_sequence},
                     {"duration_s", elapsed_s},
                     {"loops", passes},
                     {"interrupted", was_interrupted},
                     {"joints", plan.source.size()},
                     {"held_joints", plan.held},
                     {"setpoints_rejected", watch ? watch->rejected() : 0},
                     {"tracking_samples", tracking.trackingSamples()},
                     {"tracking_rms_rad", tracking.trackingRmsRad()},
                     {"tracking_max_rad", tracking.trackingMaxRad()}};
    if (failure) {
      j["failure"] = failure->kind;
      j["reason"] = failure->reason;
    }
    std::cout << j.dump() << "\n";
  }
  return failure ? kExitFailed : kExitOk;
}

const CommandRegistration kRegistration{
    "play",
    "stream a recording CSV to the controller as timestamped setpoints over DDS; stop with exit 1 "
    "on FAULT, ESTOP, HOLD or a rejected setpoint",
    [](CLI::App& sub) {
      auto o = std::make_shared<PlayOptions>();
      sub.add_option("file", o->file, "recording CSV (t, then <joint>_deg or <joint>_rad)")
          ->required();
      sub.add_flag("--loop", o->loop, "play again from the start until Ctrl-C");
      sub.add_option("--rate", o->rate_hz,
                     "publish at this rate, interpolating the file (default: the file's own rate)")
          ->check(CLI::Range(0.1, 10000.0));
      sub.add_option("--start-delay", o->start_delay_s, "seconds to wait before the first setpoint")
          ->capture_default_str()
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--wait", o->wait_s, "seconds to wait for the controller to appear")
          ->capture_default_str()
          ->check(CLI::NonNegativeNumber);
      addDomainOptions(sub, o->domain, o->security);
      addRobotOption(sub, o->robot);
      sub.add_flag("--file-order", o->file_order,
                   "send the columns in file order, without matching their names to the "
                   "controller's (also when no controller status arrives)");
      sub.add_flag("--hold-missing", o->hold_missing,
                   "hold the controller's joints the file has no column for at their position "
                   "when play starts (a four-finger tape on the Gifu Hand)");
      sub.add_flag("--json", o->json, "print a JSON summary on stdout");
      return [o] { return runPlay(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
