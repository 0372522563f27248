// `skillsynth play` against the real skillsynth-rt (issue 9): bad files are
// refused before anything is sent (exit 2), a four-finger tape plays with
// --hold-missing, the stream stops with exit 1 and the reason when the
// controller stops following it (ESTOP, FAULT, a rejected sample), and the
// bench chain (record, prepare, play) delivers every kick.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "dds_fixture.hpp"
#include "process_log.hpp"
#include "skillsynth/host/dds/status_text.hpp"
#include "skillsynth/host/recording.hpp"

namespace skillsynth::test {
namespace {

class PlayFixture : public DdsFixture {
 protected:
  /// A 30 Hz tape of `seconds` on `joints` (actuator indices), each at
  /// `q(j, t)` rad.
  std::string writeTape(const std::string& name, const std::vector<std::size_t>& joints,
                        double seconds, const std::function<double(std::size_t, double)>& q) {
    std::string path = logPath(name) + ".csv";
    std::ofstream out(path);
    out << "t";
    for (const std::size_t j : joints) {
      out << "," << config_.actuators[j].name << "_rad";
    }
    out << "\n";
    out.precision(17);
    for (int i = 0; i <= static_cast<int>(seconds * 30.0); ++i) {
      const double t = i / 30.0;
      out << t;
      for (const std::size_t j : joints) {
        out << "," << q(j, t);
      }
      out << "\n";
    }
    return path;
  }
  std::vector<std::size_t> allJoints() const {
    std::vector<std::size_t> v(jointCount());
    for (std::size_t j = 0; j < v.size(); ++j) {
      v[j] = j;
    }
    return v;
  }
  double sine(std::size_t j, double t) const {
    return midRad(j) + 0.1 * std::sin(2.0 * M_PI * 0.5 * t);
  }

  /// Runs play to its end (bounded) and returns its exit code; its output in
  /// logPath(name).
  int play(const std::string& name, std::vector<std::string> args) {
    std::vector<std::string> argv = {cli_binary_, "play"};
    argv.insert(argv.end(), args.begin(), args.end());
    argv.insert(argv.end(), {"--domain", std::to_string(domain_id_), "--json"});
    ChildProcess p(argv, logPath(name));
    const auto rc = p.wait(std::chrono::seconds(30));
    return rc.value_or(-1);
  }

  /// The controller's status as `skillsynth status` prints it (owner, writers).
  std::string controllerText() {
    const auto s = waitStatus([](const dds::Status&) { return true; }, std::chrono::seconds(5));
    return s ? "\ncontroller status:\n" + dds::statusToText(*s) : "\nno controller status\n";
  }

  std::uint64_t setpointsReceived() {
    const auto s = waitStatus([](const dds::Status&) { return true; }, std::chrono::seconds(5));
    return s ? s->setpoints_received : ~0ULL;
  }
};

TEST_F(PlayFixture, BadFilesAreRefusedWithExitTwoAndNothingSent) {
  ASSERT_NO_FATAL_FAILURE(startController(141));
  ASSERT_TRUE(command(skillsynth_proto_COMMAND_ENABLE).acknowledged);
  // A joint the controller does not have.
  const std::string foreign = logPath("foreign") + ".csv";
  std::ofstream(foreign) << "t,wrist_rad\n0,0.1\n0.0333,0.1\n";
  EXPECT_EQ(play("foreign_play", {foreign}), 2);
  EXPECT_NE(slurp(logPath("foreign_play")).find(foreign + ": column 2 ('wrist') is not a joint"),
            std::string::npos)
      << slurp(logPath("foreign_play"));
  // A four-finger tape without --hold-missing.
  std::vector<std::size_t> fingers;
  for (std::size_t j = 4; j < jointCount(); ++j) {
    fingers.push_back(j);
  }
  const std::string four =
      writeTape("four", fingers, 1.0, [this](std::size_t j, double t) { return sine(j, t); });
  EXPECT_EQ(play("four_play", {four}), 2);
  EXPECT_NE(
      slurp(logPath("four_play")).find("no column for controller joint 'thumb_j1' (and 3 more)"),
      std::string::npos)
      << slurp(logPath("four_play"));
  // A malformed line in the middle: refused by line before the first sample.
  std::string bad =
      writeTape("bad", allJoints(), 2.0, [this](std::size_t j, double t) { return sine(j, t); });
  {
    std::ofstream out(bad, std::ios::app);
    out << "2.1,1\n";
  }
  EXPECT_EQ(play("bad_play", {bad}), 2);
  EXPECT_NE(slurp(logPath("bad_play")).find(bad + ":63:"), std::string::npos)
      << slurp(logPath("bad_play"));
  // Degrees in a _rad column.
  const std::string unit =
      writeTape("unit", allJoints(), 1.0, [](std::size_t, double) { return 45.0; });
  EXPECT_EQ(play("unit_play", {unit}), 2);
  EXPECT_EQ(setpointsReceived(), 0U);
}

TEST_F(PlayFixture, NoControllerOrAStoppedOneIsRefusedWithExitOneAndNothingSent) {
  ASSERT_NO_FATAL_FAILURE(startController(146));
  const std::string tape =
      writeTape("sine", allJoints(), 1.0, [this](std::size_t j, double t) { return sine(j, t); });
  // Nobody on domain 147: no joint names to match the file's against.
  ChildProcess alone({cli_binary_, "play", tape, "--domain", "147", "--wait", "0.3"},
                     logPath("alone_play"));
  const auto rc = alone.wait(std::chrono::seconds(30));
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 1);
  EXPECT_NE(slurp(logPath("alone_play"))
                .find("skillsynth play: no controller status within 0.3 s, so no joint names to "
                      "match the file's against; nothing sent (--file-order streams the columns "
                      "as they are)\n"),
            std::string::npos)
      << slurp(logPath("alone_play"));
  ASSERT_TRUE(command(skillsynth_proto_COMMAND_ESTOP).acknowledged);
  ASSERT_TRUE(waitStatus(
      [](const dds::Status& s) { return s.safety_state == skillsynth_proto_SAFETY_STATE_ESTOP; },
      std::chrono::seconds(5)));
  EXPECT_EQ(play("estop_play", {tape}), 1);
  EXPECT_NE(
      slurp(logPath("estop_play"))
          .find("skillsynth play: the controller is in ESTOP (reset it first); nothing sent\n"),
      std::string::npos)
      << slurp(logPath("estop_play"));
  EXPECT_EQ(setpointsReceived(), 0U);
}

TEST_F(PlayFixture, AFourFingerTapePlaysWithTheThumbHeld) {
  ASSERT_NO_FATAL_FAILURE(startController(142));
  ASSERT_TRUE(command(skillsynth_proto_COMMAND_ENABLE).acknowledged);
  std::vector<std::size_t> fingers;
  for (std::size_t j = 4; j < jointCount(); ++j) {
    fingers.push_back(j);
  }
  const std::string four =
      writeTape("four", fingers, 1.5, [this](std::size_t j, double t) { return sine(j, t); });
  const std::vector<double> thumb_before = start_rad_;
  ASSERT_EQ(play("four_play", {four, "--hold-missing"}), 0) << slurp(logPath("four_play"));
  const std::string log = slurp(logPath("four_play"));
  EXPECT_NE(log.find("holding 4 joint(s) the file lacks: thumb_j1 thumb_j2 thumb_j3 thumb_j4"),
            std::string::npos)
      << log;
  const auto j = nlohmann::json::parse(log.substr(log.rfind("\n{") + 1));
  EXPECT_EQ(j["result"], "done");
  EXPECT_EQ(j["setpoints_rejected"], 0);
  EXPECT_GT(j["tracking_samples"].get<int>(), 100);
  // Every applied setpoint kept the thumb where it was; the fingers moved.
  bool fingers_moved = false;
  for (const auto& s : states()) {
    if (s.setpoint_sequence == 0 || s.safety_state != skillsynth_proto_SAFETY_STATE_ENABLED) {
      continue;
    }
    for (std::size_t t = 0; t < 4; ++t) {
      ASSERT_NEAR(s.reference_rad[t], thumb_before[t], 0.01) << "thumb joint " << t;
    }
    fingers_moved = fingers_moved || std::abs(s.reference_rad[5] - midRad(5)) > 0.05;
  }
  EXPECT_TRUE(fingers_moved);
}

TEST_F(PlayFixture, EstopWhileStreamingEndsPlayWithExitOne) {
  ASSERT_NO_FATAL_FAILURE(startController(143));
  ASSERT_TRUE(command(skillsynth_proto_COMMAND_ENABLE).acknowledged);
  const std::string tape =
      writeTape("sine", allJoints(), 2.0, [this](std::size_t j, double t) { return sine(j, t); });
  ChildProcess p(
      {cli_binary_, "play", tape, "--loop", "--json", "--domain", std::to_string(domain_id_)},
      logPath("play"));
  ASSERT_TRUE(waitState(
      [](const dds::State& s) {
        return s.setpoint_sequence != 0 && s.safety_state == skillsynth_proto_SAFETY_STATE_ENABLED;
      },
      std::chrono::seconds(20)));
  ASSERT_TRUE(command(skillsynth_proto_COMMAND_ESTOP).acknowledged);
  const auto rc = p.wait(std::chrono::seconds(10));
  ASSERT_TRUE(rc.has_value()) << "play did not stop on ESTOP";
  EXPECT_EQ(*rc, 1);
  const std::string log = slurp(logPath("play"));
  EXPECT_NE(log.find("skillsynth play: controller in ESTOP"), std::string::npos) << log;
  const auto j = nlohmann::json::parse(log.substr(log.rfind("\n{") + 1));
  EXPECT_EQ(j["failure"], "estop");
}

TEST_F(PlayFixture, AFaultWhileStreamingEndsPlayWithExitOneAndTheFault) {
  // A copy of the Gifu description whose current fault limit (0.05 A) the
  // tape's motion exceeds: the controller faults on its own (current_limit),
  // as a real overload would, while play is streaming.
  const std::string robot =
      binaryDir() + "/tests/integration/dds/play_fault_low_current_limit.yaml";
  {
    std::string yaml = slurp(envOr("SKILLSYNTH_SOURCE_DIR", ".") + "/config/gifu_hand.yaml");
    const std::size_t at = yaml.find("\n  limits:\n");
    ASSERT_NE(at, std::string::npos);
    yaml.insert(at + std::string("\n  limits:\n").size(), "    current_fault_a: 0.05\n");
    std::ofstream(robot) << yaml;
  }
  ASSERT_NO_FATAL_FAILURE(startController(149, {}, robot));
  ASSERT_TRUE(command(skillsynth_proto_COMMAND_ENABLE).acknowledged);
  // A 0.15 rad step at 1 s: the reference limiter makes it a move at
  // acceleration_max (600 rad/s^2), which needs J a / K_t = 0.39 A.
  const std::string tape = writeTape("step", allJoints(), 4.0, [this](std::size_t j, double t) {
    return midRad(j) + (t >= 1.0 ? 0.15 : 0.0);
  });
  ChildProcess p({cli_binary_, "play", tape, "--json", "--domain", std::to_string(domain_id_)},
                 logPath("play"));
  const auto rc = p.wait(std::chrono::seconds(20));
  ASSERT_TRUE(rc.has_value()) << "play did not stop on FAULT";
  EXPECT_EQ(*rc, 1);
  const std::string log = slurp(logPath("play"));
  EXPECT_NE(log.find("skillsynth play: controller FAULT: current_limit"), std::string::npos) << log;
  const auto j = nlohmann::json::parse(log.substr(log.rfind("\n{") + 1));
  EXPECT_EQ(j["failure"], "fault");
  const auto status = waitStatus(
      [](const dds::Status& s) { return s.safety_state == skillsynth_proto_SAFETY_STATE_FAULT; },
      std::chrono::seconds(5));
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(std::string(status->fault_text), "current_limit");
}

TEST_F(PlayFixture, RejectedSamplesEndPlayWithExitOne) {
  ASSERT_NO_FATAL_FAILURE(startController(144));
  ASSERT_TRUE(command(skillsynth_proto_COMMAND_ENABLE).acknowledged);
  // Joint 5 runs 0.1 rad past its upper limit from t = 1 s on.
  const double over = config_.actuators[5].limits.position_max_rad + 0.1;
  const std::string tape = writeTape("over", allJoints(), 2.0, [&](std::size_t j, double t) {
    return j == 5 && t >= 1.0 ? over : midRad(j);
  });
  ASSERT_EQ(play("over_play", {tape}), 1) << slurp(logPath("over_play"));
  const std::string log = slurp(logPath("over_play"));
  EXPECT_NE(log.find("setpoint(s) rejected by the controller"), std::string::npos) << log;
  const auto j = nlohmann::json::parse(log.substr(log.rfind("\n{") + 1));
  EXPECT_EQ(j["failure"], "rejected");
  // It stopped at the first rejection, not at the end of the file.
  EXPECT_LT(j["setpoints_sent"].get<int>(), 55);
}

// The bench chain end to end (issue 9): the mock controller driven by the
// synthetic swap, its desired angles recorded at 30 Hz, prepared at alpha =
// 2.5 with kicks, played back: every kick arrives at the controller as the
// prepared file has it, with about the planted amplitude. A row that the
// next one replaced in the controller's mailbox before a cycle took it (a
// late host's burst) is counted superseded and never applied; a kick is a
// step, so the next row carries it.
class BenchChain : public PlayFixture {
 protected:
  /// The prepared tape and the kicks planted in it.
  struct PreparedTape {
    std::string fast;
    std::vector<nlohmann::json> planted;
  };

  /// What the controller made of the prepared tape's play: play's sample
  /// numbers, and its counters over that play alone.
  struct PlayedStream {
    std::size_t states_before = 0;  ///< states() before the play
    std::uint64_t first_seq = 0;
    std::uint64_t sent = 0;
    std::uint64_t hold_seq = 0;  ///< the closing HOLD's
    std::uint64_t accepted = 0;
    std::uint64_t applied = 0;
    std::uint64_t superseded = 0;
  };

  /// The reference each row of the play put in force (the last state of the
  /// row), and what the stream asked for then, by row.
  struct RowsInForce {
    std::map<std::uint64_t, std::vector<double>> ref_by_sample;
    std::map<std::uint64_t, std::vector<double>> asked_by_sample;
    bool hold_seen = false;
    std::uint64_t cycle_gaps = 0;

    /// The rows seen in force: the last before `m`, the first at or after it.
    [[nodiscard]] std::optional<std::uint64_t> lastBefore(std::uint64_t m) const {
      const auto it = ref_by_sample.lower_bound(m);
      if (it == ref_by_sample.begin()) {
        return std::nullopt;
      }
      return std::prev(it)->first;
    }
    [[nodiscard]] std::optional<std::uint64_t> firstFrom(std::uint64_t m) const {
      const auto it = ref_by_sample.lower_bound(m);
      if (it == ref_by_sample.end()) {
        return std::nullopt;
      }
      return it->first;
    }
  };

  /// The synthetic swap played while `record` takes its desired angles at
  /// 30 Hz, then `prepare --speedup 2.5` of the recording.
  void recordAndPrepare(PreparedTape& tape) {
    const std::string domain = std::to_string(domain_id_);
    const std::string swap = logPath("swap") + ".csv";
    {
      ChildProcess demo({cli_binary_, "synth-demo", "-o", swap}, logPath("demo"));
      ASSERT_EQ(demo.wait(std::chrono::seconds(30)).value_or(-1), 0);
    }
    const std::string recorded = logPath("tape") + ".csv";
    ChildProcess record(
        {cli_binary_, "record", recorded, "--duration", "8.9", "--rate", "30", "--domain", domain},
        logPath("record"));
    ASSERT_EQ(play("play_swap", {swap}), 0) << slurp(logPath("play_swap"));
    ASSERT_EQ(record.wait(std::chrono::seconds(30)).value_or(-1), 0) << slurp(logPath("record"));
    tape.fast = logPath("fast") + ".csv";
    ChildProcess prep(
        {cli_binary_, "prepare", recorded, "-o", tape.fast, "--speedup", "2.5", "--json"},
        logPath("prepare"));
    ASSERT_EQ(prep.wait(std::chrono::seconds(60)).value_or(-1), 0) << slurp(logPath("prepare"));
    const std::string prep_log = slurp(logPath("prepare"));
    const auto pj = nlohmann::json::parse(prep_log.substr(prep_log.find('{')));
    // The recording starts before play does: the step from the controller's
    // rest posture to the tape's first sample is a kick too. The planted ones:
    for (const auto& k : pj["kicks"]) {
      const std::string joint = k["joint"];
      if (joint == "index_prox_rad" || joint == "ring_mid_rad" || joint == "thumb_j3_rad") {
        tape.planted.push_back(k);
      }
    }
    ASSERT_EQ(tape.planted.size(), 3U) << prep_log;
  }

  /// The first play ended with its HOLD setpoint: the second one alone is
  /// not followed (exit 1); after an enable it owns the stream and plays.
  /// (A new writer's samples are also not the latched owner's: rejected.)
  void reopenTheStream(const std::string& fast) {
    ASSERT_EQ(play("play_held", {fast}), 1) << slurp(logPath("play_held"));
    // Judged in HOLD, so it opens the stream (an enable in ENABLED is
    // acknowledged as already there and keeps the owner).
    const dds::CommandResult reenable = command(skillsynth_proto_COMMAND_ENABLE);
    ASSERT_TRUE(reenable.acknowledged);
    ASSERT_TRUE(reenable.accepted) << reenable.reason;
    EXPECT_EQ(reenable.judged_in_state, skillsynth_proto_SAFETY_STATE_HOLD);
  }

  /// Plays `fast` to its end, and waits until the controller has counted
  /// every row and the HOLD as accepted, then applied or superseded.
  void playOwned(const std::string& fast, PlayedStream& played) {
    played.states_before = states().size();
    const auto status_before =
        waitStatus([](const dds::Status&) { return true; }, std::chrono::seconds(5));
    ASSERT_TRUE(status_before.has_value());
    // On failure the controller's owner and per-writer table say whose stream won.
    ASSERT_EQ(play("play_fast", {fast}), 0) << slurp(logPath("play_fast")) << controllerText();
    const std::string play_log = slurp(logPath("play_fast"));
    const auto playj = nlohmann::json::parse(play_log.substr(play_log.rfind("\n{") + 1));
    EXPECT_GT(playj["tracking_samples"].get<int>(), 100);
    std::cerr << "bench chain: tracking RMS "
              << playj["tracking_rms_rad"].get<double>() * 180 / M_PI << " deg, max "
              << playj["tracking_max_rad"].get<double>() * 180 / M_PI << " deg\n";
    // Play numbers its samples first_sequence + row, the closing HOLD last.
    played.first_seq = playj["first_sequence"].get<std::uint64_t>();
    played.sent = playj["setpoints_sent"].get<std::uint64_t>();
    played.hold_seq = played.first_seq + played.sent;
    const std::uint64_t sent = played.sent;
    // The counters once the loop has taken (or superseded) the HOLD: the comms
    // thread counts accepted and superseded, the loop applied, which its status
    // snapshot reports a few cycles later.
    const auto counted = [&](const dds::Status& s) {
      return s.setpoints_applied - status_before->setpoints_applied + s.setpoints_superseded -
             status_before->setpoints_superseded;
    };
    const auto status_after = waitStatus(
        [&](const dds::Status& s) {
          return s.setpoints_accepted >= status_before->setpoints_accepted + sent + 1 &&
                 counted(s) >= sent + 1;
        },
        std::chrono::seconds(5));
    ASSERT_TRUE(status_after.has_value())
        << "not every sample of play_fast was accepted and then applied or superseded"
        << controllerText();
    EXPECT_TRUE(
        waitState([&](const dds::State& s) { return s.setpoint_sequence == played.hold_seq; },
                  std::chrono::seconds(5)));
    played.accepted = status_after->setpoints_accepted - status_before->setpoints_accepted;
    played.applied = status_after->setpoints_applied - status_before->setpoints_applied;
    played.superseded = status_after->setpoints_superseded - status_before->setpoints_superseded;
  }

  /// The rows of `played` in force in the states the controller sent since.
  RowsInForce rowsInForce(const PlayedStream& played) {
    const auto st = states();
    const std::size_t before = played.states_before;
    RowsInForce rows;
    for (std::size_t k = before; k < st.size(); ++k) {
      if (k > before && st[k].cycle > st[k - 1].cycle + 1) {
        rows.cycle_gaps += st[k].cycle - st[k - 1].cycle - 1;
      }
      const std::uint64_t seq = st[k].setpoint_sequence;
      rows.hold_seen = rows.hold_seen || seq == played.hold_seq;
      if (seq >= played.first_seq && seq < played.hold_seq &&
          st[k].safety_state == skillsynth_proto_SAFETY_STATE_ENABLED) {
        rows.ref_by_sample[seq - played.first_seq].assign(st[k].reference_rad,
                                                          st[k].reference_rad + st[k].joint_count);
        rows.asked_by_sample[seq - played.first_seq].assign(st[k].setpoint_rad,
                                                            st[k].setpoint_rad + st[k].joint_count);
      }
    }
    return rows;
  }

  /// The loop applies the newest setpoint each cycle: one that a newer one
  /// replaced in the mailbox before a cycle took it (a burst of the host's,
  /// and always when the HOLD follows the last row within a period) is never
  /// applied, and counted. Nothing else goes missing.
  static void expectEveryRowAccounted(const PlayedStream& played, const RowsInForce& rows) {
    EXPECT_EQ(played.accepted, played.sent + 1);
    EXPECT_EQ(played.applied + played.superseded, played.accepted);
    const std::uint64_t seen = rows.ref_by_sample.size() + (rows.hold_seen ? 1U : 0U);
    EXPECT_LE(seen, played.applied);
    // The state stream is best-effort: with no state sample lost, every
    // applied row was seen in force.
    if (rows.cycle_gaps == 0) {
      EXPECT_EQ(seen, played.applied);
    }
  }

  /// Kick `k` of the prepared file `out` (`out_rad` its values in rad) as the
  /// controller was asked for it and executed it.
  void expectKickDelivered(const nlohmann::json& k, const host::Recording& out,
                           const Eigen::MatrixXd& out_rad, const PlayedStream& played,
                           const RowsInForce& rows) {
    const std::string joint = host::jointName(k["joint"].get<std::string>());
    std::size_t a = 0;
    while (a < jointCount() && config_.actuators[a].name != joint) {
      ++a;
    }
    ASSERT_LT(a, jointCount()) << joint;
    const auto m = k["output_sample"].get<std::uint64_t>();
    Eigen::Index c = 0;
    while (c < static_cast<Eigen::Index>(out.columns.size()) &&
           host::jointName(out.columns[static_cast<std::size_t>(c)]) != joint) {
      ++c;
    }
    ASSERT_LT(c, static_cast<Eigen::Index>(out.columns.size()));
    const auto row = [](std::uint64_t i) { return static_cast<Eigen::Index>(i); };
    // A kick is a step that stays: when its row was superseded, the next
    // applied row carries it, so it is in force from the first applied row
    // at or after m, delayed by no more rows than were superseded.
    const auto pre = rows.lastBefore(m);
    const auto at = rows.firstFrom(m);
    ASSERT_TRUE(pre && at) << "kick sample " << m << " of " << joint
                           << ": no row in force around it";
    EXPECT_LE(*at - m, played.superseded) << joint;
    EXPECT_LE(m - *pre, 1U + played.superseded) << joint;
    // Nothing between the file and the RT side smooths a kick: the setpoint
    // the controller was asked for steps by exactly the written amount.
    const double written = out_rad(row(*at), c) - out_rad(row(*pre), c);
    const double asked = rows.asked_by_sample.at(*at)[a] - rows.asked_by_sample.at(*pre)[a];
    EXPECT_NEAR(asked, written, 1e-9) << joint;
    // A kick is a step of several degrees in one sample: faster than the
    // joint's velocity limit, so the RT side's reference limiter (issue 8)
    // executes it as the fastest move the limits allow (what the saturated
    // PD would make of the raw step anyway). It starts on the first row
    // that carries it and has covered the written displacement once a
    // trapezoid at (v_max, a_max) has had the time it needs, plus two samples.
    const auto& lim = config_.actuators[a].limits;
    const double amp = std::abs(k["amplitude_rad"].get<double>());
    const double sample_s = out.t_s[1] - out.t_s[0];
    const auto settle =
        static_cast<std::uint64_t>(std::ceil(
            (amp / lim.velocity_max_rad_s + lim.velocity_max_rad_s / lim.acceleration_max_rad_s2) /
            sample_s)) +
        2U;
    const auto done = rows.firstFrom(*at + settle);
    ASSERT_TRUE(done) << "kick sample " << m << " of " << joint << " not followed for " << settle
                      << " samples";
    const double first_step = rows.ref_by_sample.at(*at)[a] - rows.ref_by_sample.at(*pre)[a];
    EXPECT_GT(first_step * written, 0.0) << joint << ": the kick's first sample did not move";
    const double written_total = out_rad(row(*done), c) - out_rad(row(*pre), c);
    const double arrived = rows.ref_by_sample.at(*done)[a] - rows.ref_by_sample.at(*pre)[a];
    EXPECT_NEAR(arrived, written_total, 0.25 * M_PI / 180.0)
        << joint << ": kick not executed within " << settle << " samples";
    EXPECT_NEAR(amp, 8.0 * M_PI / 180.0, 1.5 * M_PI / 180.0) << joint;
    std::cerr << "bench chain: kick " << joint << " amplitude "
              << k["amplitude_rad"].get<double>() * 180 / M_PI << " deg at sample " << m
              << " (in force from " << *at << "), written " << written_total * 180 / M_PI
              << " deg, reference moved " << arrived * 180 / M_PI << " deg by sample " << *done
              << " (first " << first_step * 180 / M_PI << " deg)\n";
  }
};

TEST_F(BenchChain, RecordPreparePlayDeliversEveryKick) {
  ASSERT_NO_FATAL_FAILURE(startController(145));
  ASSERT_TRUE(command(skillsynth_proto_COMMAND_ENABLE).acknowledged);
  PreparedTape tape;
  ASSERT_NO_FATAL_FAILURE(recordAndPrepare(tape));
  ASSERT_NO_FATAL_FAILURE(reopenTheStream(tape.fast));
  PlayedStream played;
  ASSERT_NO_FATAL_FAILURE(playOwned(tape.fast, played));
  const RowsInForce rows = rowsInForce(played);
  std::cerr << "bench chain: " << played.sent << " rows + HOLD accepted " << played.accepted
            << ", applied " << played.applied << ", superseded " << played.superseded
            << "; rows seen in force " << rows.ref_by_sample.size() << ", state cycles missing "
            << rows.cycle_gaps << "\n";
  expectEveryRowAccounted(played, rows);
  const host::Recording out = host::readRecording(tape.fast);
  const Eigen::MatrixXd out_rad = host::valuesRad(out);
  for (const auto& k : tape.planted) {
    ASSERT_NO_FATAL_FAILURE(expectKickDelivered(k, out, out_rad, played, rows));
  }
}

}  // namespace
}  // namespace skillsynth::test
