// Stream ownership, command results and lifespans, and flood resistance of
// the comms thread, between real processes over loopback DDS: skillsynth-rt
// and this test's participants (the owner host, and a second host as its own
// DDS participant), or the `skillsynth` binary. Every wait is bounded and on
// a condition; a sleep only paces a stream.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "dds_fixture.hpp"
#include "skillsynth/host/dds/state_stats.hpp"
#include "skillsynth/host/dds/status_text.hpp"

namespace skillsynth::test {
namespace {

constexpr auto kWait = std::chrono::seconds(10);

std::string guidOf(dds_entity_t writer) {
  dds_guid_t guid{};
  EXPECT_EQ(dds_get_guid(writer, &guid), DDS_RETCODE_OK);
  std::uint8_t raw[16];
  std::memcpy(raw, guid.v, sizeof raw);
  return dds::guidText(raw);
}

/// The status's counters of the writer `guid` (nullptr when not listed).
const skillsynth_proto_WriterCounters* writerRow(const dds::Status& s, const std::string& guid) {
  for (const auto& w : s.writers) {
    if (dds::guidText(w.guid) == guid) {
      return &w;
    }
  }
  return nullptr;
}

class StreamOwnerTest : public DdsFixture {
 protected:
  /// The states collected from index `from` on, for a failure message: how
  /// many in each safety state, the setpoint sequences in force, the cycles
  /// missing (lost state samples).
  std::string stateSummary(std::size_t from) {
    const auto st = states();
    std::map<int, std::size_t> by_state;
    std::uint64_t lo = ~0ULL;
    std::uint64_t hi = 0;
    std::uint64_t missing = 0;
    for (std::size_t k = from; k < st.size(); ++k) {
      ++by_state[st[k].safety_state];
      lo = std::min(lo, st[k].setpoint_sequence);
      hi = std::max(hi, st[k].setpoint_sequence);
      if (k > from && st[k].cycle > st[k - 1].cycle + 1) {
        missing += st[k].cycle - st[k - 1].cycle - 1;
      }
    }
    std::ostringstream o;
    o << st.size() - std::min(from, st.size()) << " states since (by safety state:";
    for (const auto& [state, n] : by_state) {
      o << " " << state << ":" << n;
    }
    o << "), setpoint sequences " << lo << ".." << hi << ", cycles missing " << missing;
    return o.str();
  }
  dds::Status latestStatus() {
    return waitStatus([](const dds::Status&) { return true; }, kWait).value_or(dds::Status{});
  }

  /// A second host: its own participant and setpoint writer.
  void startSecondHost() {
    second_ = std::make_unique<dds::Domain>(domain_id_);
    second_writer_ = std::make_unique<dds::Writer<dds::Setpoint>>(*second_);
    ASSERT_TRUE(second_writer_->waitForReaders(1, kWait));
  }

  /// Writes `msg` from a raw command writer (no help from sendCommand) and
  /// waits for its result in the status.
  std::optional<skillsynth_proto_CommandResult> rawCommand(dds::CommandMsg msg) {
    if (!command_writer_) {
      command_writer_ = std::make_unique<dds::Writer<dds::CommandMsg>>(*host_);
      EXPECT_TRUE(command_writer_->waitForReaders(1, kWait));
    }
    msg.sequence_number = static_cast<std::uint64_t>(dds::monotonicNs());
    msg.stamp_ns = dds::monotonicNs();
    command_writer_->write(msg);
    std::optional<skillsynth_proto_CommandResult> found;
    (void)waitStatus(
        [&](const dds::Status& s) {
          found = dds::findCommandResult(s, msg.sequence_number);
          return found.has_value();
        },
        kWait);
    return found;
  }

  /// A command addressed to `robot`, its lifespan ending at `valid_until_ns`.
  static dds::CommandMsg commandTo(const std::string& robot, std::uint8_t kind,
                                   std::int64_t valid_until_ns) {
    dds::CommandMsg msg{};
    std::memcpy(msg.robot_id, robot.c_str(), robot.size() + 1);
    msg.kind = kind;
    msg.valid_until_ns = valid_until_ns;
    return msg;
  }

  /// The controller's clock now, as its newest status says.
  std::int64_t controllerNowNs() {
    const auto s = waitStatus([](const dds::Status&) { return true; }, kWait);
    EXPECT_TRUE(s.has_value());
    return s ? s->stamp_ns : 0;
  }

  std::vector<double> midPositions() const {
    std::vector<double> q(jointCount());
    for (std::size_t j = 0; j < q.size(); ++j) {
      q[j] = midRad(j);
    }
    return q;
  }

  std::unique_ptr<dds::Domain> second_;
  std::unique_ptr<dds::Writer<dds::Setpoint>> second_writer_;
  std::unique_ptr<dds::Writer<dds::CommandMsg>> command_writer_;
};

#ifndef SKILLSYNTH_DDS_FLOOD_TEST  // built into dds_integration_test

TEST_F(StreamOwnerTest, SecondPublisherIsRejectedAndCountedPerWriter) {
  ASSERT_NO_FATAL_FAILURE(startController(121));
  ASSERT_NO_FATAL_FAILURE(startSecondHost());
  ASSERT_TRUE(command(skillsynth_proto_COMMAND_ENABLE).accepted);
  startStreaming(100.0);
  ASSERT_TRUE(waitState([](const dds::State& s) { return s.setpoint_sequence != 0; }, kWait));

  // The second host interleaves 50 valid setpoints, numbered above the
  // owner's, at the owner's rate.
  constexpr std::uint64_t kIntruderBase = 1'000'000'000'000ULL;
  constexpr int kIntruderSamples = 50;
  for (int i = 0; i < kIntruderSamples; ++i) {
    second_writer_->write(
        makeSetpoint(kIntruderBase + static_cast<std::uint64_t>(i), sinePositions(0.01 * i)));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // pacing the stream
  }
  const std::string owner = guidOf(setpoint_writer_->handle());
  const std::string intruder = guidOf(second_writer_->handle());
  const auto counted = waitStatus(
      [&](const dds::Status& s) {
        const auto* row = writerRow(s, intruder);
        return row != nullptr && row->rejected_not_owner >= kIntruderSamples;
      },
      kWait);
  stopStreaming();
  ASSERT_TRUE(counted) << "the second writer's rejections never showed per writer";
  EXPECT_EQ(dds::guidText(counted->stream_owner), owner);
  const auto* intruder_row = writerRow(*counted, intruder);
  const auto* owner_row = writerRow(*counted, owner);
  ASSERT_NE(owner_row, nullptr);
  EXPECT_EQ(intruder_row->rejected_not_owner, static_cast<std::uint64_t>(kIntruderSamples));
  EXPECT_EQ(intruder_row->accepted, 0U);
  EXPECT_FALSE(intruder_row->owner);
  EXPECT_TRUE(owner_row->owner);
  EXPECT_GT(owner_row->accepted, 0U);
  EXPECT_EQ(owner_row->rejected_not_owner, 0U);
  EXPECT_GE(counted->rejected_not_owner, static_cast<std::uint64_t>(kIntruderSamples));
  EXPECT_EQ(counted->setpoints_rejected, counted->rejected_not_owner);
  for (const auto& s : states()) {
    ASSERT_LT(s.setpoint_sequence, kIntruderBase)
        << "cycle " << s.cycle << " applied the second host's setpoint";
  }
}

TEST_F(StreamOwnerTest, HostWithLowerSequenceBaseTakesOverAfterDisableEnable) {
  ASSERT_NO_FATAL_FAILURE(startController(122));
  ASSERT_NO_FATAL_FAILURE(startSecondHost());
  ASSERT_TRUE(command(skillsynth_proto_COMMAND_ENABLE).accepted);
  next_sequence_ = 1'000'000'000;  // the first host's base: high
  startStreaming(100.0);
  ASSERT_TRUE(
      waitState([](const dds::State& s) { return s.setpoint_sequence >= 1'000'000'000; }, kWait));
  stopStreaming();

  // The second host (a rebooted machine) starts at 1: not the owner.
  const std::string second = guidOf(second_writer_->handle());
  second_writer_->write(makeSetpoint(1, midPositions()));
  const auto refused = waitStatus(
      [&](const dds::Status& s) {
        const auto* row = writerRow(s, second);
        return row != nullptr && row->rejected_not_owner == 1;
      },
      kWait);
  ASSERT_TRUE(refused) << "the second host's sample was not rejected as not_owner";
  EXPECT_STREQ(refused->last_rejection, "not_owner");

  // Hand over: disable, enable; the second host's low sequences now own.
  // The first host is gone (the story: it rebooted as the second): its last
  // setpoint is stale, so the enable starts with no stream running. Were it
  // still fresh, the enable would count it as the running stream and its
  // watchdog would hold the joints once it went stale, unless the second
  // host's first sample came before: a race on a loaded machine (measured
  // under stress-ng --cpu 2: 2 of 95 runs held 2 cycles after the enable,
  // all 28 samples then taken in HOLD).
  const auto timeout_ns = static_cast<std::int64_t>(config_.safety.setpoint_timeout_s * 1e9);
  ASSERT_TRUE(
      waitStatus([&](const dds::Status& s) { return s.setpoint_age_ns > timeout_ns; }, kWait));
  ASSERT_TRUE(command(skillsynth_proto_COMMAND_DISABLE).accepted);
  ASSERT_TRUE(command(skillsynth_proto_COMMAND_ENABLE).accepted);
  const std::size_t enabled_from = states().size();
  for (std::uint64_t seq = 2; seq < 30; ++seq) {
    second_writer_->write(makeSetpoint(seq, midPositions()));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // pacing the stream
  }
  EXPECT_TRUE(waitState(
      [](const dds::State& s) {
        return s.setpoint_sequence >= 2 && s.setpoint_sequence < 30 &&
               s.safety_state == skillsynth_proto_SAFETY_STATE_ENABLED;
      },
      kWait))
      << "the second host's stream never applied after disable/enable; "
      << stateSummary(enabled_from) << "\n"
      << dds::statusToText(latestStatus());
  const auto owned = waitStatus(
      [&](const dds::Status& s) { return dds::guidText(s.stream_owner) == second; }, kWait);
  ASSERT_TRUE(owned);
  EXPECT_EQ(owned->stream_owner_changes, 2U);
  EXPECT_EQ(writerRow(*owned, second)->rejected_sequence, 0U);
}

TEST_F(StreamOwnerTest, EnableAndResetWithoutRobotIdAreRefused) {
  ASSERT_NO_FATAL_FAILURE(startController(123));
  const std::int64_t until = controllerNowNs() + 2'000'000'000;
  auto r = rawCommand(commandTo("", skillsynth_proto_COMMAND_ENABLE, until));
  ASSERT_TRUE(r) << "no result for the broadcast enable";
  EXPECT_EQ(r->result, skillsynth_proto_COMMAND_REFUSED);
  EXPECT_STREQ(r->reason, "robot_id_required");
  ASSERT_TRUE(last_status_);
  EXPECT_EQ(last_status_->safety_state, skillsynth_proto_SAFETY_STATE_DISABLED);

  // A broadcast estop still stops every controller; a broadcast reset does not clear it.
  r = rawCommand(commandTo("", skillsynth_proto_COMMAND_ESTOP, 0));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->result, skillsynth_proto_COMMAND_ACCEPTED);
  r = rawCommand(commandTo("", skillsynth_proto_COMMAND_RESET, controllerNowNs() + 2'000'000'000));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->result, skillsynth_proto_COMMAND_REFUSED);
  EXPECT_STREQ(r->reason, "robot_id_required");
  EXPECT_EQ(last_status_->safety_state, skillsynth_proto_SAFETY_STATE_ESTOP);
  // Named, the reset is accepted.
  r = rawCommand(
      commandTo(config_.name, skillsynth_proto_COMMAND_RESET, controllerNowNs() + 2'000'000'000));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->result, skillsynth_proto_COMMAND_ACCEPTED);
  EXPECT_TRUE(waitStatus(
      [](const dds::Status& s) { return s.safety_state == skillsynth_proto_SAFETY_STATE_DISABLED; },
      kWait));
}

TEST_F(StreamOwnerTest, StaleEnableDoesNotAct) {
  ASSERT_NO_FATAL_FAILURE(startController(124));
  // A retransmission that arrives after its lifespan: valid until a moment
  // the controller's clock has passed.
  const std::int64_t now = controllerNowNs();
  auto r = rawCommand(commandTo(config_.name, skillsynth_proto_COMMAND_ENABLE, now - 1));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->result, skillsynth_proto_COMMAND_REFUSED);
  EXPECT_STREQ(r->reason, "expired");
  r = rawCommand(commandTo(config_.name, skillsynth_proto_COMMAND_ENABLE, 0));
  ASSERT_TRUE(r);
  EXPECT_STREQ(r->reason, "no_lifespan");
  r = rawCommand(commandTo(config_.name, skillsynth_proto_COMMAND_ENABLE, now + 60'000'000'000));
  ASSERT_TRUE(r);
  EXPECT_STREQ(r->reason, "lifespan_too_long");
  // None acted: never ENABLED, outputs zero, up to a few cycles later.
  const std::int64_t after = dds::monotonicNs() + 50'000'000;
  ASSERT_TRUE(waitState([&](const dds::State& s) { return s.stamp_ns > after; }, kWait));
  for (const auto& s : states()) {
    ASSERT_NE(s.safety_state, skillsynth_proto_SAFETY_STATE_ENABLED) << "cycle " << s.cycle;
    ASSERT_TRUE(
        std::all_of(s.command_a, s.command_a + s.joint_count, [](double a) { return a == 0.0; }))
        << "cycle " << s.cycle;
  }
  // A fresh one does.
  const auto fresh = command(skillsynth_proto_COMMAND_ENABLE);
  EXPECT_TRUE(fresh.accepted) << fresh.reason;
}

TEST_F(StreamOwnerTest, RefusedEnableMakesTheCommandExitOneWithTheReason) {
  ASSERT_NO_FATAL_FAILURE(startController(125));
  ASSERT_TRUE(command(skillsynth_proto_COMMAND_ESTOP).accepted);
  const std::string log = logPath("enable");
  ChildProcess enable({cli_binary_, "command", "enable", "--robot", config_.name, "--domain",
                       std::to_string(domain_id_), "--json"},
                      log);
  const auto rc = enable.wait(std::chrono::seconds(20));
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 1) << "a refused enable must fail the command, see " << log;
  std::ifstream in(log);
  std::string line;
  nlohmann::json j;
  std::string text;
  while (std::getline(in, line)) {
    if (!line.empty() && line.front() == '{') {
      j = nlohmann::json::parse(line);
    } else {
      text += line + "\n";
    }
  }
  ASSERT_TRUE(j.is_object()) << "no JSON in " << log;
  EXPECT_EQ(j["result"], "refused");
  EXPECT_EQ(j["reason"], "not_allowed_in_state");
  EXPECT_NE(text.find("refused by " + config_.name + ": not_allowed_in_state"), std::string::npos)
      << text;
  EXPECT_NE(text.find("ESTOP"), std::string::npos) << text;

  // Without --robot, enable is bad usage before anything is sent.
  ChildProcess anonymous({cli_binary_, "command", "enable", "--domain", std::to_string(domain_id_)},
                         logPath("enable_anonymous"));
  const auto rc2 = anonymous.wait(std::chrono::seconds(20));
  ASSERT_TRUE(rc2.has_value());
  EXPECT_EQ(*rc2, 2);
}

#else  // built into dds_flood_test, which runs alone

/// Latency of the owner's setpoints applied in [first, last] sequence, from the state stream.
dds::LatencyFigures applyLatency(const std::vector<dds::State>& states, std::uint64_t first,
                                 std::uint64_t last, std::set<std::uint64_t>& applied) {
  std::vector<std::int64_t> ns;
  for (const auto& s : states) {
    if (s.setpoint_sequence < first || s.setpoint_sequence > last ||
        !applied.insert(s.setpoint_sequence).second) {
      continue;
    }
    ns.push_back(s.setpoint_applied_ns - s.setpoint_stamp_ns);
  }
  return dds::latencyFigures(ns);
}

TEST_F(StreamOwnerTest, FloodFromASecondWriterDoesNotStarveTheOwner) {
  ASSERT_NO_FATAL_FAILURE(startController(126));
  ASSERT_NO_FATAL_FAILURE(startSecondHost());
  {
    const dds::CommandResult enable = command(skillsynth_proto_COMMAND_ENABLE);
    ASSERT_TRUE(enable.accepted) << "delivered " << enable.delivered << ", acknowledged "
                                 << enable.acknowledged << ", reason '" << enable.reason
                                 << "', judged in state " << int{enable.judged_in_state};
  }
  const auto before = waitStatus([](const dds::Status&) { return true; }, kWait);
  ASSERT_TRUE(before);
  constexpr double kOwnerHz = 50.0;
  constexpr auto kPhase = std::chrono::seconds(3);
  const std::uint64_t quiet_first = next_sequence_;
  startStreaming(kOwnerHz);
  std::this_thread::sleep_for(kPhase);  // the quiet phase: pacing the experiment
  const std::uint64_t flood_first = next_sequence_;
  const auto quiet_status = waitStatus([](const dds::Status&) { return true; }, kWait);

  // The flood: valid setpoints numbered above the owner's, 100 000 per
  // second, from another participant (bursts of 100 per millisecond).
  std::atomic<bool> flooding{true};
  std::atomic<std::uint64_t> flood_sent{0};
  std::int64_t flood_ns = 0;
  std::thread flood([&] {
    dds::Setpoint sp = makeSetpoint(1'000'000'000'000ULL, midPositions());
    const std::int64_t t0 = dds::monotonicNs();
    std::int64_t next = t0;
    while (flooding.load()) {
      for (int i = 0; i < 100; ++i) {
        ++sp.sequence_number;
        sp.stamp_ns = dds::monotonicNs();
        second_writer_->write(sp);
      }
      flood_sent += 100;
      next += 1'000'000;
      std::this_thread::sleep_until(
          std::chrono::steady_clock::time_point(std::chrono::nanoseconds(next)));
    }
    flood_ns = dds::monotonicNs() - t0;
  });
  std::this_thread::sleep_for(kPhase);  // the flood phase
  const std::uint64_t flood_last = next_sequence_ - 1;
  const auto flood_status = waitStatus([](const dds::Status&) { return true; }, kWait);
  stopStreaming();
  flooding = false;
  flood.join();
  const std::uint64_t owner_sent = next_sequence_ - quiet_first;

  // Every owner sample accepted and applied, none of the flood's.
  const std::string owner = guidOf(setpoint_writer_->handle());
  const std::string flooder = guidOf(second_writer_->handle());
  const auto after = waitStatus(
      [&](const dds::Status& s) {
        const auto* row = writerRow(s, owner);
        return row != nullptr && row->accepted >= owner_sent &&
               s.setpoints_applied - before->setpoints_applied >= owner_sent;
      },
      kWait);
  ASSERT_TRUE(last_status_);
  const dds::Status& last = after ? *after : *last_status_;
  const auto* owner_row = writerRow(last, owner);
  const auto* flood_row = writerRow(last, flooder);
  ASSERT_NE(owner_row, nullptr);
  ASSERT_NE(flood_row, nullptr);
  // Every owner sample that reached the controller was taken into the
  // mailbox: none was replaced by a flood sample in the reader's history or
  // rejected. (Received counts what reached the topic filter; on a machine
  // loaded past what the UDP receive buffer absorbs the kernel drops
  // packets of both writers before DDS sees them: reported, not asserted.)
  EXPECT_EQ(last.setpoints_received - flood_row->rejected_not_owner, owner_row->accepted)
      << "owner samples that arrived were lost or rejected under the flood";
  EXPECT_EQ(owner_row->rejected_not_owner + owner_row->rejected_rate_limited +
                owner_row->rejected_invalid + owner_row->rejected_sequence,
            0U);

  // The loop applies what the mailbox holds at each cycle (newest wins): on
  // this shared non-RT machine a stall of the loop longer than the owner's
  // period (20 ms) lets a newer owner sample replace one, flood or not (the
  // stalls are in the log as overruns), so this bound is loose on purpose.
  const std::uint64_t applied_count = last.setpoints_applied - before->setpoints_applied;
  EXPECT_LE(applied_count, owner_row->accepted);
  EXPECT_GE(static_cast<double>(applied_count), 0.9 * static_cast<double>(owner_row->accepted))
      << "owner samples not applied by the loop";
  EXPECT_EQ(flood_row->accepted, 0U);
  EXPECT_GT(flood_row->rejected_not_owner, 0U);
  const auto st = states();
  for (const auto& s : st) {
    ASSERT_LT(s.setpoint_sequence, 1'000'000'000'000ULL) << "the flood drove cycle " << s.cycle;
  }

  std::set<std::uint64_t> applied;
  const auto quiet = applyLatency(st, quiet_first, flood_first - 1, applied);
  const auto flooded = applyLatency(st, flood_first, flood_last, applied);
  const double rate =
      static_cast<double>(flood_sent.load()) / (static_cast<double>(flood_ns) * 1e-9);
  std::cerr << "owner: " << owner_sent << " sent, " << owner_row->accepted << " accepted, "
            << applied_count << " applied by the loop\n";
  std::cerr << "flood: " << flood_sent.load() << " samples in "
            << static_cast<double>(flood_ns) * 1e-9 << " s (" << rate << "/s); rejected not_owner "
            << flood_row->rejected_not_owner << ", received " << last.setpoints_received << "\n"
            << "owner publish->apply without flood: n " << quiet.count << " p50 " << quiet.p50_us
            << " us p99 " << quiet.p99_us << " us max " << quiet.max_us << " us\n"
            << "owner publish->apply with flood:    n " << flooded.count << " p50 "
            << flooded.p50_us << " us p99 " << flooded.p99_us << " us max " << flooded.max_us
            << " us\n";
  if (quiet_status && flood_status) {
    std::cerr << "loop: overruns " << quiet_status->overruns - before->overruns << " quiet, "
              << flood_status->overruns - quiet_status->overruns
              << " flooded; wake-up p99 (whole run) " << flood_status->wakeup.p99_us << " us\n";
  }
}

#endif

}  // namespace
}  // namespace skillsynth::test
