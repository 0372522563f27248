// Two real processes over loopback DDS: skillsynth-rt (--hal mock --source
// dds) and a host peer (this test's participant, or the `skillsynth` binary).
// Every wait is on a condition with a bound; no test sleeps for an event.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "dds_fixture.hpp"
#include "skillsynth/host/dds/state_stats.hpp"

namespace skillsynth::test {
namespace {

constexpr auto kAckTimeout = std::chrono::seconds(10);

bool allZero(const dds::State& s) {
  for (std::uint32_t j = 0; j < s.joint_count; ++j) {
    if (s.command_a[j] != 0.0) {
      return false;
    }
  }
  return true;
}

TEST_F(DdsFixture, SetpointsArriveInOrderAndAreTracked) {
  ASSERT_NO_FATAL_FAILURE(startController(111));
  ASSERT_TRUE(command(skillsynth_proto_COMMAND_ENABLE).acknowledged);
  startStreaming(100.0);
  // The enable ramp is 0.5 s; then 2 s of tracking.
  const std::int64_t track_from_ns =
      dds::monotonicNs() + static_cast<std::int64_t>((config_.safety.enable_ramp_s + 0.5) * 1e9);
  ASSERT_TRUE(
      waitState([&](const dds::State& s) { return s.stamp_ns > track_from_ns + 2'000'000'000; },
                std::chrono::seconds(20)));
  stopStreaming();
  const auto st = states();
  std::map<std::uint64_t, std::vector<double>> sent;
  {
    const std::lock_guard<std::mutex> lock(sent_mutex_);
    sent = sent_;
  }
  ASSERT_GT(sent.size(), 200U);

  std::uint64_t last_seq = 0;
  std::uint64_t last_cycle = 0;
  std::set<std::uint64_t> applied;
  dds::StateStats stats;
  for (const auto& s : st) {
    EXPECT_GT(s.cycle, last_cycle) << "state samples out of cycle order";
    last_cycle = s.cycle;
    EXPECT_GE(s.setpoint_sequence, last_seq)
        << "setpoint in force went backwards at cycle " << s.cycle;
    last_seq = s.setpoint_sequence;
    if (s.setpoint_sequence == 0) {
      continue;
    }
    ASSERT_TRUE(sent.count(s.setpoint_sequence))
        << "applied a setpoint never sent: " << s.setpoint_sequence;
    applied.insert(s.setpoint_sequence);
    if (s.stamp_ns > track_from_ns && s.safety_state == skillsynth_proto_SAFETY_STATE_ENABLED) {
      stats.add(s);
      // Zero-order hold, rate-limited: after the ramp the reference is the
      // setpoint sent, or on its way there at the joint's velocity limit
      // within the 10 ms the sample is in force.
      const auto& q = sent.at(s.setpoint_sequence);
      for (std::size_t j = 0; j < jointCount(); ++j) {
        ASSERT_NEAR(s.reference_rad[j], q[j], config_.actuators[j].limits.velocity_max_rad_s * 0.01)
            << "joint " << j << " cycle " << s.cycle;
      }
    }
  }
  // A 500 Hz loop applies nearly every setpoint of a 100 Hz stream; a late
  // cycle on a loaded machine lets the mailbox replace one (newest wins).
  EXPECT_GE(static_cast<double>(applied.size()), 0.85 * static_cast<double>(sent.size()));
  ASSERT_GT(stats.trackingSamples(), 500U);
  EXPECT_LT(stats.trackingRmsRad(), 0.05) << "tracking RMS " << stats.trackingRmsRad() << " rad";
  const auto status = waitStatus([](const dds::Status&) { return true; }, kAckTimeout);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->setpoints_rejected, 0U);
  EXPECT_EQ(status->safety_state, skillsynth_proto_SAFETY_STATE_ENABLED);
  std::cerr << "applied " << applied.size() << "/" << sent.size() << " setpoints, tracking RMS "
            << stats.trackingRmsRad() << " rad, max " << stats.trackingMaxRad() << " rad\n";
}

TEST_F(DdsFixture, InvalidSetpointsAreRejectedAndCounted) {
  ASSERT_NO_FATAL_FAILURE(startController(112));
  const std::size_t n = jointCount();
  std::vector<double> mid(n);
  for (std::size_t j = 0; j < n; ++j) {
    mid[j] = midRad(j);
  }
  // Sends one sample and waits until the controller has accounted for it
  // (best-effort KEEP_LAST 1: the next one must not overwrite it unseen).
  std::uint64_t received = 0;
  const auto send_and_wait = [&](const dds::Setpoint& sp) {
    setpoint_writer_->write(sp);
    const auto s = waitStatus(
        [&](const dds::Status& st) { return st.setpoints_received > received; }, kAckTimeout);
    EXPECT_TRUE(s.has_value()) << "setpoint " << sp.sequence_number << " never accounted";
    received = s ? s->setpoints_received : received + 1;
    return s;
  };
  ASSERT_TRUE(send_and_wait(makeSetpoint(10, mid)));  // valid

  auto nan = makeSetpoint(11, mid);
  nan.position_rad[3] = std::numeric_limits<double>::quiet_NaN();
  auto s = send_and_wait(nan);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->rejected_non_finite, 1U);
  EXPECT_STREQ(s->last_rejection, "not_finite");

  auto wrong_count = makeSetpoint(12, std::vector<double>(mid.begin(), mid.end() - 1));
  s = send_and_wait(wrong_count);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->rejected_joint_count, 1U);

  auto out_of_limit = makeSetpoint(13, mid);
  out_of_limit.position_rad[5] = config_.actuators[5].limits.position_max_rad + 0.1;
  s = send_and_wait(out_of_limit);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->rejected_limit, 1U);

  s = send_and_wait(makeSetpoint(5, mid));  // older than the accepted 10
  ASSERT_TRUE(s);
  EXPECT_EQ(s->rejected_sequence, 1U);
  EXPECT_STREQ(s->last_rejection, "stale_sequence");

  s = send_and_wait(makeSetpoint(14, mid));  // valid again
  ASSERT_TRUE(s);
  EXPECT_EQ(s->setpoints_received, 6U);
  EXPECT_EQ(s->setpoints_rejected, 4U);
  EXPECT_EQ(s->rejected_other, 0U);

  // None of the rejected ones ever reached the loop.
  ASSERT_TRUE(waitState([](const dds::State& st) { return st.setpoint_sequence == 14; },
                        std::chrono::seconds(5)));
  for (const auto& st : states()) {
    EXPECT_TRUE(st.setpoint_sequence == 0 || st.setpoint_sequence == 10 ||
                st.setpoint_sequence == 14)
        << "cycle " << st.cycle << " applied setpoint " << st.setpoint_sequence;
  }
}

TEST_F(DdsFixture, EstopFromAnotherProcessZeroesOutputsWithinOneCycle) {
  ASSERT_NO_FATAL_FAILURE(startController(113));
  ASSERT_TRUE(command(skillsynth_proto_COMMAND_ENABLE).acknowledged);
  startStreaming(100.0);
  // Tracking a moving reference: the outputs are busy.
  const std::int64_t busy_after_ns =
      dds::monotonicNs() + static_cast<std::int64_t>((config_.safety.enable_ramp_s + 0.3) * 1e9);
  ASSERT_TRUE(
      waitState([&](const dds::State& s) { return s.stamp_ns > busy_after_ns && !allZero(s); },
                std::chrono::seconds(20)));

  ChildProcess estop(
      {cli_binary_, "command", "estop", "--domain", std::to_string(domain_id_), "--json"},
      logPath("estop"));
  const auto rc = estop.wait(std::chrono::seconds(20));
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 0) << "skillsynth command estop failed, see " << logPath("estop");
  const auto status = waitStatus(
      [](const dds::Status& s) { return s.safety_state == skillsynth_proto_SAFETY_STATE_ESTOP; },
      kAckTimeout);
  ASSERT_TRUE(status);
  const std::int64_t arrived_ns = status->last_command_received_ns;
  ASSERT_GT(arrived_ns, 0);
  ASSERT_TRUE(waitState([&](const dds::State& s) { return s.stamp_ns > arrived_ns + 20'000'000; },
                        std::chrono::seconds(5)));
  stopStreaming();

  // c0: the first cycle stamped after the command reached the command ring.
  // Cycle c0 may have popped the ring just before; cycle c0 + 1 cannot have.
  const auto st = states();
  std::optional<std::uint64_t> c0;
  bool busy_before = false;
  for (const auto& s : st) {
    if (s.stamp_ns <= arrived_ns) {
      busy_before = busy_before || !allZero(s);
      continue;
    }
    if (!c0) {
      c0 = s.cycle;
    }
    if (s.cycle >= *c0 + 1) {
      EXPECT_TRUE(allZero(s)) << "cycle " << s.cycle << " (c0 " << *c0 << ") still drives outputs";
      EXPECT_EQ(s.safety_state, skillsynth_proto_SAFETY_STATE_ESTOP) << "cycle " << s.cycle;
    }
  }
  EXPECT_TRUE(busy_before) << "outputs were already zero before the estop: the test proves nothing";
  ASSERT_TRUE(c0.has_value());
  // Where the outputs actually went to zero, for the log.
  for (const auto& s : st) {
    if (s.stamp_ns > arrived_ns - 4'000'000 && allZero(s)) {
      std::cerr << "estop arrived at cycle ~" << *c0 << ", outputs zero from cycle " << s.cycle
                << " (" << static_cast<double>(s.stamp_ns - arrived_ns) * 1e-3
                << " us after arrival)\n";
      break;
    }
  }
}

/// A 30 Hz recording CSV of the test sine on the robot's actuators, `seconds` long.
std::string writeSineCsv(const std::string& path,
                         const std::function<std::vector<double>(double)>& q, std::size_t n_joints,
                         const hal::RobotConfig& config, double seconds) {
  std::ofstream out(path);
  out << "# test sine for the DDS integration tests\nt";
  for (std::size_t j = 0; j < n_joints; ++j) {
    out << "," << config.actuators[j].name << "_rad";
  }
  out << "\n";
  out.precision(17);
  for (int i = 0; i <= static_cast<int>(seconds * 30.0); ++i) {
    const double t = i / 30.0;
    out << t;
    for (double v : q(t)) {
      out << "," << v;
    }
    out << "\n";
  }
  return path;
}

TEST_F(DdsFixture, KillingTheHostPutsTheControllerInHoldWithinTheWatchdogTimeout) {
  ASSERT_NO_FATAL_FAILURE(startController(114));
  ASSERT_TRUE(command(skillsynth_proto_COMMAND_ENABLE).acknowledged);
  const std::string csv = writeSineCsv(
      logPath("sine") + ".csv", [this](double t) { return sinePositions(t); }, jointCount(),
      config_, 4.0);
  ChildProcess play({cli_binary_, "play", csv, "--loop", "--domain", std::to_string(domain_id_)},
                    logPath("play"));
  // The stream is in force once an applied setpoint shows in the state.
  ASSERT_TRUE(waitState(
      [](const dds::State& s) {
        return s.setpoint_sequence != 0 && s.safety_state == skillsynth_proto_SAFETY_STATE_ENABLED;
      },
      std::chrono::seconds(20)))
      << "play never drove the controller, see " << logPath("play");
  const std::int64_t started_ns = dds::monotonicNs();
  ASSERT_TRUE(waitState([&](const dds::State& s) { return s.stamp_ns > started_ns + 500'000'000; },
                        std::chrono::seconds(10)));
  play.signal(SIGKILL);
  ASSERT_TRUE(play.wait(std::chrono::seconds(5)).has_value());
  const auto hold = waitStatus(
      [](const dds::Status& s) { return s.safety_state == skillsynth_proto_SAFETY_STATE_HOLD; },
      std::chrono::seconds(5));
  ASSERT_TRUE(hold) << "no HOLD after the host died";
  // The status can arrive before the state of the same cycle (two topics):
  // wait until the collector has a HOLD state too.
  ASSERT_TRUE(waitState(
      [](const dds::State& s) { return s.safety_state == skillsynth_proto_SAFETY_STATE_HOLD; },
      std::chrono::seconds(5)))
      << "the status says HOLD, but no state does";

  // In the state stream: the first HOLD cycle and the last setpoint applied before it.
  const auto st = states();
  const dds::State* before = nullptr;
  const dds::State* first_hold = nullptr;
  for (const auto& s : st) {
    if (s.safety_state == skillsynth_proto_SAFETY_STATE_HOLD) {
      first_hold = &s;
      break;
    }
    before = &s;
  }
  ASSERT_NE(first_hold, nullptr);
  ASSERT_NE(before, nullptr);
  const std::int64_t timeout_ns =
      static_cast<std::int64_t>(config_.safety.setpoint_timeout_s * 1e9);
  const std::int64_t applied_ns = first_hold->setpoint_applied_ns;
  ASSERT_GT(applied_ns, 0);
  const std::int64_t hold_after_ns = first_hold->stamp_ns - applied_ns;
  // The watchdog fires at the first cycle past the timeout: not before it, and
  // the cycle before was still within it (the stamps are the cycles' HAL
  // reads, a few microseconds after their control time: 0.5 ms slack).
  constexpr std::int64_t kStampSlackNs = 500'000;
  EXPECT_GT(hold_after_ns, timeout_ns - kStampSlackNs);
  EXPECT_LE(before->stamp_ns - applied_ns, timeout_ns + kStampSlackNs);
  const std::int64_t period_ns = config_.period_ns;
  // In control time the watchdog is exact; report what the clock saw.
  std::cerr << "HOLD " << static_cast<double>(hold_after_ns) * 1e-6
            << " ms after the last setpoint was applied (timeout "
            << static_cast<double>(timeout_ns) * 1e-6 << " ms, period "
            << static_cast<double>(period_ns) * 1e-6 << " ms)\n";
  EXPECT_LE(hold_after_ns, timeout_ns + period_ns + kStampSlackNs)
      << "HOLD later than the watchdog timeout plus one cycle";
}

TEST_F(DdsFixture, LateJoiningMonitorSeesTheCurrentStatus) {
  ASSERT_NO_FATAL_FAILURE(startController(115));
  const auto acked = command(skillsynth_proto_COMMAND_ENABLE);
  ASSERT_TRUE(acked.acknowledged);

  // A reader created now gets the last status at once (transient-local): its
  // first sample was published before the reader existed.
  const std::int64_t joined_ns = dds::monotonicNs();
  dds::Reader<dds::Status> late(*host_);
  const auto first = dds::waitForStatus(late, "", std::chrono::seconds(5));
  ASSERT_TRUE(first);
  EXPECT_LT(first->stamp_ns, joined_ns) << "the late joiner waited for a new publication";
  EXPECT_EQ(first->safety_state, skillsynth_proto_SAFETY_STATE_ENABLED);
  EXPECT_EQ(first->last_command_sequence, acked.sequence);

  // And a separate process: `skillsynth status --json`.
  const std::string out_path = logPath("status");
  ChildProcess status(
      {cli_binary_, "status", "--json", "--domain", std::to_string(domain_id_), "--timeout", "5"},
      out_path);
  const auto rc = status.wait(std::chrono::seconds(20));
  ASSERT_TRUE(rc.has_value());
  ASSERT_EQ(*rc, 0);
  std::ifstream in(out_path);
  std::string line;
  nlohmann::json j;
  while (std::getline(in, line)) {
    if (!line.empty() && line.front() == '{') {
      j = nlohmann::json::parse(line);
    }
  }
  ASSERT_TRUE(j.is_object()) << "no JSON in " << out_path;
  EXPECT_EQ(j["state"], "ENABLED");
  EXPECT_EQ(j["robot"], config_.name);
  EXPECT_EQ(j["joints"].size(), jointCount());
  EXPECT_EQ(j["joints"][0], config_.actuators[0].name);
}

// The host tools start from the hand's measured posture (play's held
// joints, teleop's start, calibrate's first move): with two controllers on
// one domain, each must take its own robot's state.
TEST_F(DdsFixture, WaitForStateTakesTheNamedRobotsStateOnly) {
  ASSERT_NO_FATAL_FAILURE(startController(118));
  dds::Reader<dds::State> reader(*host_);
  dds::Writer<dds::State> other(*host_);
  ASSERT_TRUE(other.waitForReaders(1, std::chrono::seconds(5)));
  dds::State fake{};
  std::strcpy(fake.robot_id, "other_hand");
  fake.joint_count = 2;
  fake.position_rad[0] = 0.75;
  // The other robot's states keep arriving, newest last, while ours do too.
  for (int i = 0; i < 20; ++i) {
    fake.cycle = static_cast<std::uint64_t>(i);
    other.write(fake);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const auto ours = dds::waitForState(reader, config_.name, std::chrono::seconds(5));
  ASSERT_TRUE(ours);
  EXPECT_EQ(dds::robotIdOf(ours->robot_id), config_.name);
  EXPECT_EQ(ours->joint_count, jointCount());
  other.write(fake);
  const auto theirs = dds::waitForState(reader, "other_hand", std::chrono::seconds(5));
  ASSERT_TRUE(theirs);
  EXPECT_EQ(theirs->joint_count, 2U);
  EXPECT_DOUBLE_EQ(theirs->position_rad[0], 0.75);
  const std::int64_t t0 = dds::monotonicNs();
  EXPECT_FALSE(dds::waitForState(reader, "no_such_robot", std::chrono::milliseconds(300)));
  EXPECT_GE(dds::monotonicNs() - t0, 300'000'000) << "gave up before its timeout";
}

// `skillsynth monitor --csv --json` against a running controller: the state
// stream on disk under its own name (no .part left), a row per sample the
// summary counts, the columns named from the status.
TEST_F(DdsFixture, MonitorRecordsTheStateStreamToCsvAndSummarisesIt) {
  ASSERT_NO_FATAL_FAILURE(startController(119));
  const std::string csv_path = logPath("monitor") + ".csv";
  const std::string out_path = logPath("monitor");
  ChildProcess monitor({cli_binary_, "monitor", "--csv", csv_path, "--duration", "1", "--json",
                        "--domain", std::to_string(domain_id_)},
                       out_path);
  const auto rc = monitor.wait(std::chrono::seconds(20));
  ASSERT_TRUE(rc.has_value());
  ASSERT_EQ(*rc, 0) << out_path;
  EXPECT_FALSE(std::filesystem::exists(csv_path + ".part"));
  std::ifstream out(out_path);
  std::string line;
  nlohmann::json j;
  std::string recorded;
  while (std::getline(out, line)) {
    if (!line.empty() && line.front() == '{') {
      j = nlohmann::json::parse(line);
    } else if (line.rfind("skillsynth monitor: ", 0) == 0) {
      recorded = line;
    }
  }
  ASSERT_TRUE(j.is_object()) << "no JSON in " << out_path;
  EXPECT_EQ(j["status"]["robot"], config_.name);
  const auto samples = j["state_samples"].get<std::size_t>();
  EXPECT_GT(samples, 10U) << "a second of a running controller's states";

  std::ifstream csv(csv_path);
  std::string comment;
  std::string header;
  ASSERT_TRUE(std::getline(csv, comment));
  ASSERT_TRUE(std::getline(csv, header));
  EXPECT_EQ(comment, "# skillsynth monitor: JointState stream (SI units)");
  EXPECT_EQ(header.rfind("t,cycle,state," + config_.actuators[0].name + "_pos_rad,", 0), 0U)
      << header;
  std::size_t rows = 0;
  double last_t = -1.0;
  while (std::getline(csv, line)) {
    const double t = std::stod(line.substr(0, line.find(',')));
    EXPECT_GT(t, last_t) << "row " << rows;
    last_t = t;
    ++rows;
  }
  EXPECT_GE(rows, samples);  // the summary skips a repeated cycle, the recording does not
  EXPECT_EQ(recorded,
            "skillsynth monitor: " + std::to_string(rows) + " state samples -> " + csv_path);
}

// Domain 116 is kept free of controllers for this test.
TEST_F(DdsFixture, StatusExitsNonZeroWhenNoControllerAnswers) {
  domain_id_ = 116;  // named once, for lint.dds_domains
  const std::string domain = std::to_string(domain_id_);
  source_dir_ = envOr("SKILLSYNTH_SOURCE_DIR", ".");
  binary_dir_ = binaryDir();
  const std::string uri =
      "file://" + std::filesystem::absolute(source_dir_ + "/config/dds/loopback.xml").string();
  ::setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  ChildProcess status({hostCli(), "status", "--domain", domain, "--timeout", "0.5"},
                      logPath("status"));
  const auto rc = status.wait(std::chrono::seconds(20));
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 1);
  // monitor too: its summary says it saw nothing, and so does its exit code.
  ChildProcess monitor({hostCli(), "monitor", "--domain", domain, "--duration", "0.2", "--json"},
                       logPath("monitor"));
  const auto monitor_rc = monitor.wait(std::chrono::seconds(20));
  ASSERT_TRUE(monitor_rc.has_value());
  EXPECT_EQ(*monitor_rc, 1);
  std::ifstream in(logPath("monitor"));
  const std::string log((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(log.find("\"status\":null"), std::string::npos) << log;
  EXPECT_NE(log.find("\"state_samples\":0"), std::string::npos) << log;
  EXPECT_NE(log.find("skillsynth monitor: nothing received on domain " + domain + "\n"),
            std::string::npos)
      << log;
  // record gives up after --wait, and writes nothing.
  const std::string tape = logPath("record") + ".csv";
  ChildProcess record(
      {hostCli(), "record", tape, "--duration", "1", "--wait", "0.25", "--domain", domain},
      logPath("record"));
  const auto record_rc = record.wait(std::chrono::seconds(20));
  ASSERT_TRUE(record_rc.has_value());
  EXPECT_EQ(*record_rc, 1);
  std::ifstream record_log(logPath("record"));
  EXPECT_EQ(
      std::string((std::istreambuf_iterator<char>(record_log)), std::istreambuf_iterator<char>()),
      "skillsynth record: no controller answered on domain " + domain + " within 0.25 s\n");
  EXPECT_FALSE(std::filesystem::exists(tape));
}

}  // namespace
}  // namespace skillsynth::test
