// The stream of `skillsynth play`: timestamped JointSetpoint samples at the
// file's own rate (or --rate, then linearly interpolated), with a progress
// line on stderr. Ctrl-C stops cleanly: a last HOLD-mode setpoint tells the
// controller to hold at once instead of waiting for its setpoint watchdog.
//
// Issue 9: the controller's status is watched while streaming and play stops
// with exit 1 and the reason on FAULT, ESTOP, HOLD or any rejected setpoint;
// the progress line carries the tracking error.

#include "play_session.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "command_registry.hpp"
#include "skillsynth/host/dds/controller_client.hpp"
#include "skillsynth/host/dds/interrupt.hpp"
#include "skillsynth/host/dds/state_stats.hpp"
#include "skillsynth/host/dds/status_text.hpp"
#include "skillsynth/host/dds/stream_watch.hpp"

namespace skillsynth::cli {
namespace {

namespace dds = host::dds;
using dds::stateName;

/// One play: the controller met and the columns matched to its joints, the
/// tape streamed while its status is watched, the end held and reported.
class PlaySession {
 public:
  PlaySession(const PlayOptions& o, const PlayTape& tape)
      : o_(o),
        tape_(tape),
        wait_(std::chrono::duration_cast<std::chrono::nanoseconds>(
            std::chrono::duration<double>(o.wait_s))) {}

  int run() {
    dds::installInterruptHandler();
    domain_.emplace(o_.domain, o_.security);
    writer_.emplace(*domain_);
    status_reader_.emplace(*domain_);
    state_reader_.emplace(*domain_);
    if (!meetController()) {
      return kExitFailed;
    }
    stream();
    finish();
    return report();
  }

 private:
  /// The controller's status, the column plan against its joints, the held
  /// joints' positions; false (said) when it is missing or faulted.
  bool meetController() {
    status_ = dds::waitForStatus(*status_reader_, o_.robot, wait_);
    if (!status_ && !o_.file_order) {
      std::cerr << "skillsynth play: no controller status within " << o_.wait_s
                << " s, so no joint names to match the file's against; nothing sent "
                   "(--file-order streams the columns as they are)\n";
      return false;
    }
    plan_ =
        planColumns(o_.file, tape_.joints(),
                    status_ ? std::optional<std::vector<std::string>>(dds::jointNamesOf(*status_))
                            : std::nullopt,
                    o_.file_order, o_.hold_missing);
    if (status_ && (status_->safety_state == skillsynth_proto_SAFETY_STATE_FAULT ||
                    status_->safety_state == skillsynth_proto_SAFETY_STATE_ESTOP)) {
      std::cerr << "skillsynth play: the controller is in " << stateName(status_->safety_state)
                << " (reset it first); nothing sent\n";
      return false;
    }
    if (!holdMissingJoints()) {
      return false;
    }
    // Best-effort samples written before the controller's reader matched are lost.
    if (!writer_->waitForReaders(1, std::chrono::duration_cast<std::chrono::milliseconds>(wait_))) {
      std::cerr << "skillsynth play: no setpoint reader matched yet; streaming anyway\n";
    }
    if (status_) {
      watch_.emplace(*status_);
    }
    received_before_ = status_ ? status_->setpoints_received : 0;
    return true;
  }

  /// Held joints stay where they are now: the newest measured position.
  bool holdMissingJoints() {
    held_rad_.assign(plan_.source.size(), 0.0);
    if (plan_.held.empty()) {
      return true;
    }
    const std::optional<dds::State> now = dds::waitForState(*state_reader_, o_.robot, wait_);
    if (!now || now->joint_count != plan_.source.size()) {
      std::cerr << "skillsynth play: no joint state to hold " << plan_.held.size()
                << " joint(s) at; nothing sent\n";
      return false;
    }
    for (std::size_t j = 0; j < plan_.source.size(); ++j) {
      held_rad_[j] = now->position_rad[j];
    }
    std::cerr << "skillsynth play: holding " << plan_.held.size() << " joint(s) the file lacks:";
    for (const std::string& h : plan_.held) {
      std::cerr << " " << h;
    }
    std::cerr << "\n";
    return true;
  }

  /// The controller's new statuses (watched: the first failure is kept) and
  /// this robot's joint states (tracking error).
  void poll(bool ended) {
    statuses_.clear();
    status_reader_->takeAll(statuses_);
    if (watch_) {
      const auto f = watch_->updateFrom(statuses_, o_.robot, ended);
      if (f && !failure_) {
        failure_ = f;
      }
    }
    states_.clear();
    state_reader_->takeAll(states_);
    for (const auto& st : states_) {
      if (o_.robot.empty() || dds::robotIdOf(st.robot_id) == o_.robot) {
        tracking_.add(st);
      }
    }
  }

  /// Every publication of the tape until its end, Ctrl-C or a failure.
  void stream() {
    std::memcpy(msg_.robot_id, o_.robot.c_str(),
                std::min(o_.robot.size(), sizeof(msg_.robot_id) - 1));
    msg_.joint_count = static_cast<std::uint32_t>(plan_.source.size());
    msg_.mode = skillsynth_proto_SETPOINT_MODE_POSITION;
    // Sequences start at CLOCK_MONOTONIC in microseconds: a new `play` always
    // starts above any earlier stream's last sequence (streams run below 1 MHz),
    // so the controller's stale-sequence check accepts it.
    sequence_ = static_cast<std::uint64_t>(dds::monotonicNs() / 1000);
    // The k-th publication (k from 0) carries first_sequence + k, the closing
    // HOLD first_sequence + sent: what matches the state stream's
    // setpoint_sequence to a row of the file.
    first_sequence_ = sequence_ + 1;
    tty_ = isatty(STDERR_FILENO) != 0;
    t0_ns_ = dds::monotonicNs() + static_cast<std::int64_t>(o_.start_delay_s * 1e9);
    std::int64_t last_progress_ns = 0;
    for (std::uint64_t k = 0;; ++k) {
      const std::optional<PlayPublication> p = tape_.publication(k, o_.rate_hz, o_.loop);
      if (!p) {
        break;
      }
      dds::sleepUntilUnlessInterrupted(t0_ns_ +
                                       static_cast<std::int64_t>(std::llround(p->t_rel_s * 1e9)));
      poll(false);
      if (dds::interrupted() || failure_) {
        break;
      }
      tape_.positionsAt(p->t_local_s, plan_, held_rad_, msg_.position_rad);
      msg_.sequence_number = ++sequence_;
      msg_.stamp_ns = dds::monotonicNs();
      writer_->write(msg_);
      ++sent_;
      passes_ = p->loop + 1;
      // In place 5 times a second on a terminal; a line a second into a log.
      if (msg_.stamp_ns - last_progress_ns > (tty_ ? 200'000'000 : 1'000'000'000)) {
        last_progress_ns = msg_.stamp_ns;
        printProgress(*p);
      }
    }
  }

  void printProgress(const PlayPublication& p) const {
    std::fprintf(
        stderr,
        "%splay %s: t %.2f / %.2f s  loop %llu  sent %llu  %s  tracking rms %.3f max "
        "%.3f deg  rejected %llu%s",
        tty_ ? "\r" : "", o_.file.c_str(), p.t_local_s, tape_.spanS(),
        static_cast<unsigned long long>(p.loop) + 1, static_cast<unsigned long long>(sent_),
        watch_ ? stateName(watch_->latest().safety_state) : "no status",
        tracking_.trackingRmsRad() * 180.0 / M_PI, tracking_.trackingMaxRad() * 180.0 / M_PI,
        static_cast<unsigned long long>(watch_ ? watch_->rejected() : 0), tty_ ? "\033[K" : "\n");
  }

  /// The closing HOLD, then the last samples' fate.
  void finish() {
    was_interrupted_ = dds::interrupted() && !failure_;
    // Hold where we are: faster than the controller's watchdog and explicit.
    msg_.mode = skillsynth_proto_SETPOINT_MODE_HOLD;
    msg_.sequence_number = ++sequence_;
    msg_.stamp_ns = dds::monotonicNs();
    writer_->write(msg_);
    elapsed_s_ = static_cast<double>(dds::monotonicNs() - t0_ns_) * 1e-9;
    // Wait (bounded) for a status that counts every setpoint sent, so a
    // rejection of the final ones is not missed.
    if (watch_ && !failure_) {
      const std::int64_t until = dds::monotonicNs() + 1'000'000'000;
      while (dds::monotonicNs() < until &&
             watch_->latest().setpoints_received < received_before_ + sent_ + 1) {
        (void)status_reader_->wait(std::chrono::milliseconds(50));
        poll(true);
      }
      poll(true);
      if (!failure_ && sent_ > 0) {
        failure_ = watch_->notFollowed();
      }
    }
  }

  /// The closing line (and the failure's reason) on stderr, --json's summary.
  int report() const {
    const char* result = failure_ ? "failed" : was_interrupted_ ? "interrupted" : "done";
    std::fprintf(
        stderr, "%splay %s: %s after %llu setpoints, %.2f s; tracking rms %.3f max %.3f deg\n",
        tty_ ? "\r\033[K" : "", o_.file.c_str(), result, static_cast<unsigned long long>(sent_),
        elapsed_s_, tracking_.trackingRmsRad() * 180.0 / M_PI,
        tracking_.trackingMaxRad() * 180.0 / M_PI);
    if (failure_) {
      std::fprintf(stderr, "skillsynth play: %s\n", failure_->reason.c_str());
    }
    if (o_.json) {
      nlohmann::json j{{"file", o_.file},
                       {"result", result},
                       {"setpoints_sent", sent_},
                       {"first_sequence", first_sequence_},
                       {"duration_s", elapsed_s_},
                       {"loops", passes_},
                       {"interrupted", was_interrupted_},
                       {"joints", plan_.source.size()},
                       {"held_joints", plan_.held},
                       {"setpoints_rejected", watch_ ? watch_->rejected() : 0},
                       {"tracking_samples", tracking_.trackingSamples()},
                       {"tracking_rms_rad", tracking_.trackingRmsRad()},
                       {"tracking_max_rad", tracking_.trackingMaxRad()}};
      if (failure_) {
        j["failure"] = failure_->kind;
        j["reason"] = failure_->reason;
      }
      std::cout << j.dump() << "\n";
    }
    return failure_ ? kExitFailed : kExitOk;
  }

  const PlayOptions& o_;
  const PlayTape& tape_;
  const std::chrono::nanoseconds wait_;
  std::optional<dds::Domain> domain_;
  std::optional<dds::Writer<dds::Setpoint>> writer_;
  std::optional<dds::Reader<dds::Status>> status_reader_;
  std::optional<dds::Reader<dds::State>> state_reader_;
  std::optional<dds::Status> status_;
  ColumnPlan plan_;
  std::vector<double> held_rad_;
  std::optional<dds::StreamWatch> watch_;
  std::uint64_t received_before_ = 0;
  std::optional<dds::StreamFailure> failure_;
  dds::StateStats tracking_;
  std::vector<dds::Status> statuses_;
  std::vector<dds::State> states_;
  dds::Setpoint msg_{};
  std::uint64_t sequence_ = 0;
  std::uint64_t first_sequence_ = 0;
  bool tty_ = false;
  std::int64_t t0_ns_ = 0;
  std::uint64_t sent_ = 0;
  std::uint64_t passes_ = 0;  // passes through the file begun
  bool was_interrupted_ = false;
  double elapsed_s_ = 0.0;
};

}  // namespace

int runPlaySession(const PlayOptions& o, const PlayTape& tape) {
  PlaySession session(o, tape);
  return session.run();
}

}  // namespace skillsynth::cli
