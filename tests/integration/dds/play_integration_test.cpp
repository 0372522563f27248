// `skillsynth play` against the real skillsynth-rt (issue 9): bad files are
// refused before anything is sent (exit 2), a four-finger tape plays with
// --hold-missing, and the stream stops with exit 1 and the reason when the
// controller stops following it (ESTOP, FAULT, a rejected sample).

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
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
    const std::string path = logPath(name) + ".csv";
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
// prepared file has it, with about the planted amplitude.
TEST_F(PlayFixture, RecordPreparePlayDeliversEveryKick) {
  ASSERT_NO_FATAL_FAILURE(startController(145));
  ASSERT_TRUE(command(skillsynth_proto_COMMAND_ENABLE).acknowledged);
  const std::string domain = std::to_string(domain_id_);
  const std::string swap = logPath("swap") + ".csv";
  {
    ChildProcess demo({cli_binary_, "synth-demo", "-o", swap}, logPath("demo"));
    ASSERT_EQ(demo.wait(std::chrono::seconds(30)).value_or(-1), 0);
  }
  const std::string tape = logPath("tape") + ".csv";
  ChildProcess record(
      {cli_binary_, "record", tape, "--duration", "8.9", "--rate", "30", "--domain", domain},
      logPath("record"));
  ASSERT_EQ(play("play_swap", {swap}), 0) << slurp(logPath("play_swap"));
  ASSERT_EQ(record.wait(std::chrono::seconds(30)).value_or(-1), 0) << slurp(logPath("record"));
  const std::string fast = logPath("fast") + ".csv";
  ChildProcess prep({cli_binary_, "prepare", tape, "-o", fast, "--speedup", "2.5", "--json"},
                    logPath("prepare"));
  ASSERT_EQ(prep.wait(std::chrono::seconds(60)).value_or(-1), 0) << slurp(logPath("prepare"));
  const std::string prep_log = slurp(logPath("prepare"));
  const auto pj = nlohmann::json::parse(prep_log.substr(prep_log.find('{')));
  // The recording starts before play does: the step from the controller's
  // rest posture to the tape's first sample is a kick too. The planted ones:
  std::vector<nlohmann::json> planted;
  for (const auto& k : pj["kicks"]) {
    const std::string joint = k["joint"];
    if (joint == "index_prox_rad" || joint == "ring_mid_rad" || joint == "thumb_j3_rad") {
      planted.push_back(k);
    }
  }
  ASSERT_EQ(planted.size(), 3U) << prep_log;

  // The first play ended with its HOLD setpoint: the second one alone is
  // not followed (exit 1); after an enable it owns the stream and plays.
  // (A new writer's samples are also not the latched owner's: rejected.)
  ASSERT_EQ(play("play_held", {fast}), 1) << slurp(logPath("play_held"));
  // Judged in HOLD, so it opens the stream (an enable in ENABLED is
  // acknowledged as already there and keeps the owner).
  const dds::CommandResult reenable = command(skillsynth_proto_COMMAND_ENABLE);
  ASSERT_TRUE(reenable.acknowledged);
  ASSERT_TRUE(reenable.accepted) << reenable.reason;
  EXPECT_EQ(reenable.judged_in_state, skillsynth_proto_SAFETY_STATE_HOLD);
  const std::size_t before = states().size();
  // On failure the controller's owner and per-writer table say whose stream won.
  ASSERT_EQ(play("play_fast", {fast}), 0) << slurp(logPath("play_fast")) << controllerText();
  const std::string play_log = slurp(logPath("play_fast"));
  const auto playj = nlohmann::json::parse(play_log.substr(play_log.rfind("\n{") + 1));
  EXPECT_GT(playj["tracking_samples"].get<int>(), 100);
  std::cerr << "bench chain: tracking RMS " << playj["tracking_rms_rad"].get<double>() * 180 / M_PI
            << " deg, max " << playj["tracking_max_rad"].get<double>() * 180 / M_PI << " deg\n";

  // The reference each setpoint of the second play put in force, by its
  // place in the stream (play numbers its samples consecutively).
  const auto st = states();
  // Sequences above every earlier stream's are this play's.
  std::uint64_t earlier = 0;
  for (std::size_t k = 0; k < before && k < st.size(); ++k) {
    earlier = std::max(earlier, st[k].setpoint_sequence);
  }
  std::uint64_t first_seq = ~0ULL;
  for (std::size_t k = before; k < st.size(); ++k) {
    if (st[k].setpoint_sequence > earlier) {
      first_seq = std::min(first_seq, st[k].setpoint_sequence);
    }
  }
  std::map<std::uint64_t, std::vector<double>> ref_by_sample;
  std::map<std::uint64_t, std::vector<double>> asked_by_sample;
  for (std::size_t k = before; k < st.size(); ++k) {
    if (st[k].setpoint_sequence >= first_seq &&
        st[k].safety_state == skillsynth_proto_SAFETY_STATE_ENABLED) {
      ref_by_sample[st[k].setpoint_sequence - first_seq].assign(
          st[k].reference_rad, st[k].reference_rad + st[k].joint_count);
      asked_by_sample[st[k].setpoint_sequence - first_seq].assign(
          st[k].setpoint_rad, st[k].setpoint_rad + st[k].joint_count);
    }
  }
  const host::Recording out = host::readRecording(fast);
  const Eigen::MatrixXd out_rad = host::valuesRad(out);
  for (const auto& k : planted) {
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
    // Nothing between the file and the RT side smooths a kick: the setpoint
    // the controller was asked for steps by exactly the written amount.
    ASSERT_TRUE(asked_by_sample.count(m) && asked_by_sample.count(m - 1))
        << "kick sample " << m << " of " << joint << " never applied";
    const double written = out_rad(row(m), c) - out_rad(row(m - 1), c);
    const double asked = asked_by_sample[m][a] - asked_by_sample[m - 1][a];
    EXPECT_NEAR(asked, written, 1e-9) << joint;
    // A kick is a step of several degrees in one sample: faster than the
    // joint's velocity limit, so the RT side's reference limiter (issue 8)
    // executes it as the fastest move the limits allow (what the saturated
    // PD would make of the raw step anyway). It starts on the kick's own
    // sample and has covered the written displacement once a trapezoid at
    // (v_max, a_max) has had the time it needs, plus two samples.
    const auto& lim = config_.actuators[a].limits;
    const double amp = std::abs(k["amplitude_rad"].get<double>());
    const double sample_s = out.t_s[1] - out.t_s[0];
    const auto settle =
        static_cast<std::uint64_t>(std::ceil(
            (amp / lim.velocity_max_rad_s + lim.velocity_max_rad_s / lim.acceleration_max_rad_s2) /
            sample_s)) +
        2U;
    ASSERT_TRUE(ref_by_sample.count(m) && ref_by_sample.count(m - 1) &&
                ref_by_sample.count(m + settle))
        << "kick sample " << m << " of " << joint << " not followed for " << settle << " samples";
    const double first_step = ref_by_sample[m][a] - ref_by_sample[m - 1][a];
    EXPECT_GT(first_step * written, 0.0) << joint << ": the kick's first sample did not move";
    const double written_total = out_rad(row(m + settle), c) - out_rad(row(m - 1), c);
    const double arrived = ref_by_sample[m + settle][a] - ref_by_sample[m - 1][a];
    EXPECT_NEAR(arrived, written_total, 0.25 * M_PI / 180.0)
        << joint << ": kick not executed within " << settle << " samples";
    EXPECT_NEAR(amp, 8.0 * M_PI / 180.0, 1.5 * M_PI / 180.0) << joint;
    std::cerr << "bench chain: kick " << joint << " amplitude "
              << k["amplitude_rad"].get<double>() * 180 / M_PI << " deg, written "
              << written_total * 180 / M_PI << " deg, reference moved " << arrived * 180 / M_PI
              << " deg in " << settle << " samples (first " << first_step * 180 / M_PI << " deg)\n";
  }
}

}  // namespace
}  // namespace skillsynth::test
