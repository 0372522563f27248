// Teleoperation end to end with real processes: `mocap-synth` writes a take
// whose fingertips follow a known joint motion, `mocap-replay` streams it in
// real time over UDP with injected faults (lost, late, occluded, jumped),
// `teleop` maps it to setpoints for the real skillsynth-rt --hal mock, and
// the mock's joints follow; the recorded tape is accepted by `prepare`.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "dds_fixture.hpp"
#include "process_log.hpp"
#include "skillsynth/host/recording.hpp"

namespace skillsynth::test {
namespace {

class TeleopFixture : public DdsFixture {
 protected:
  int runCli(const std::string& name, const std::vector<std::string>& args,
             std::chrono::seconds timeout = std::chrono::seconds(60)) {
    std::vector<std::string> argv = {cli_binary_};
    argv.insert(argv.end(), args.begin(), args.end());
    ChildProcess p(argv, logPath(name));
    return p.wait(timeout).value_or(-1);
  }
  /// Writes the synthetic take, its identity calibration and its truth,
  /// and the fingertips in the hand frame as a CSV.
  void synth(double seconds) {
    take_ = logPath("take") + ".tsv";
    tips_ = logPath("tips") + ".csv";
    calib_ = logPath("calib") + ".yaml";
    truth_ = logPath("truth") + ".csv";
    ASSERT_EQ(runCli("synth", {"mocap-synth", "-o", take_, "--calib-out", calib_, "--truth", truth_,
                               "--fingertips-csv", tips_, "--duration", std::to_string(seconds),
                               "--rate", "30"}),
              0)
        << slurp(logPath("synth"));
  }
  /// Starts teleop on a free port and waits until it listens (its IK tables
  /// are built); the port it bound is in endpoint_.
  std::unique_ptr<ChildProcess> startTeleop(const std::vector<std::string>& extra,
                                            const std::string& labels = {}) {
    std::vector<std::string> argv = {cli_binary_, "teleop",
                                     "--calib",   calib_,
                                     "--labels",  labels.empty() ? take_ : labels,
                                     "--tip",     "thumb=Thumb",
                                     "--tip",     "index=Index",
                                     "--tip",     "middle=Middle",
                                     "--listen",  "127.0.0.1:0",
                                     "--domain",  std::to_string(domain_id_),
                                     "--robot",   config_.name,
                                     "--enable",  "--json"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    auto p = std::make_unique<ChildProcess>(argv, logPath("teleop"));
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while ((endpoint_ = listenedEndpoint(logPath("teleop"))).empty()) {
      if (std::chrono::steady_clock::now() > end || p->wait(std::chrono::milliseconds(50))) {
        ADD_FAILURE() << "teleop never listened: " << slurp(logPath("teleop"));
        return p;
      }
    }
    return p;
  }
  /// Waits for teleop to end on its own (--idle-exit) with exit 0 and reads
  /// its JSON report.
  void finishTeleop(ChildProcess& teleop, nlohmann::json& report) {
    const auto rc = teleop.wait(std::chrono::seconds(20));
    ASSERT_TRUE(rc.has_value()) << "teleop did not stop after the stream ended";
    EXPECT_EQ(*rc, 0) << slurp(logPath("teleop"));
    report = lastJson(logPath("teleop"));
    ASSERT_TRUE(report.is_object()) << slurp(logPath("teleop"));
  }
  std::size_t joint(const std::string& name) const {
    for (std::size_t j = 0; j < jointCount(); ++j) {
      if (config_.actuators[j].name == name) {
        return j;
      }
    }
    return jointCount();
  }

  std::string take_, tips_, calib_, truth_;
  std::string endpoint_;  // teleop's ADDR:PORT, from its "listening on" line
};

TEST_F(TeleopFixture, AReplayedTakeWithFaultsDrivesTheMockAndRecordsAPreparableTape) {
  ASSERT_NO_FATAL_FAILURE(startController(171));
  ASSERT_NO_FATAL_FAILURE(synth(6.0));
  const std::string tape = logPath("tape") + ".csv";
  auto teleop = startTeleop({"--record", tape, "--idle-exit", "1"});
  ASSERT_FALSE(HasFailure());
  // 181 frames: every 50th lost (3), every 37th late (4), the index tip
  // occluded for 11 frames, the middle tip jumping 80 mm once (frame 120).
  ASSERT_EQ(runCli("replay",
                   {"mocap-replay", take_, "--to", endpoint_, "--drop-every", "50", "--late-every",
                    "37", "--occlude", "Index@60:70", "--jump", "Middle@120:80", "--json"}),
            0)
      << slurp(logPath("replay"));
  nlohmann::json report;
  ASSERT_NO_FATAL_FAILURE(finishTeleop(*teleop, report));
  const auto& c = report["counters"];
  EXPECT_EQ(report["result"], "done");
  // A late frame is a gap too when its successor came first: 3 + 4.
  EXPECT_EQ(c["lost_frames"], 7) << report.dump();
  EXPECT_EQ(c["late_frames"], 4) << report.dump();
  EXPECT_EQ(c["frames"], 181 - 3 - 4) << report.dump();
  EXPECT_EQ(c["tip_occluded"], 11) << report.dump();
  // 11 occluded + 1 jumped finger-frames, and every finger on each step a
  // lost or late frame left without a packet (a timeout step).
  EXPECT_GE(c["timeouts"].get<int>(), 7) << report.dump();
  EXPECT_GE(c["extrapolated"].get<int>() + c["held"].get<int>(), 12 + 3 * 7) << report.dump();
  EXPECT_EQ(c["jumps"], 1) << report.dump();
  EXPECT_EQ(c["non_finite"], 0);
  EXPECT_EQ(report["setpoints_rejected"], 0);
  EXPECT_GT(report["received_to_applied"]["count"].get<int>(), 100) << report.dump();

  // The mock followed: its measured index_prox swept the truth's range.
  const host::Recording truth = host::readRecording(truth_);
  const std::size_t prox = joint("index_prox");
  double lo = 1e9;
  double hi = -1e9;
  for (const auto& s : states()) {
    ASSERT_TRUE(std::isfinite(s.reference_rad[prox]));
    if (s.safety_state == skillsynth_proto_SAFETY_STATE_ENABLED) {
      lo = std::min(lo, s.position_rad[prox]);
      hi = std::max(hi, s.position_rad[prox]);
    }
  }
  Eigen::Index truth_col = 0;
  for (std::size_t k = 0; k < truth.columns.size(); ++k) {
    if (truth.columns[k] == "index_prox_rad") {
      truth_col = static_cast<Eigen::Index>(k);
    }
  }
  const double truth_span =
      truth.values.col(truth_col).maxCoeff() - truth.values.col(truth_col).minCoeff();
  EXPECT_GT(hi - lo, 0.8 * truth_span) << "measured " << lo << ".." << hi;

  // The tape: one row per frame at 30 Hz, equal to the truth away from the
  // faults and the ramp-in, and accepted by prepare.
  const host::Recording rec = host::readRecording(tape);
  ASSERT_EQ(rec.sampleCount(), 181U);
  Eigen::Index tape_col = -1;
  for (std::size_t k = 0; k < rec.columns.size(); ++k) {
    if (rec.columns[k] == "index_prox_rad") {
      tape_col = static_cast<Eigen::Index>(k);
    }
  }
  ASSERT_GE(tape_col, 0);
  double worst = 0.0;
  for (Eigen::Index i = 10; i < 181; ++i) {
    if ((i >= 55 && i <= 80) || i % 37 == 36 || i % 50 == 49 || i % 37 == 0 || i % 50 == 0) {
      continue;  // the injected faults' frames and their neighbours
    }
    worst = std::max(worst, std::abs(rec.values(i, tape_col) - truth.values(i, truth_col)));
  }
  EXPECT_LT(worst, 2e-3);
  EXPECT_EQ(runCli("prepare", {"prepare", tape, "-o", logPath("prepared") + ".csv"}), 0)
      << slurp(logPath("prepare"));
}

TEST_F(TeleopFixture, AReplayedTakeDrivesTheSimulatedHand) {
  // The same loop on skillsynth-rt --hal mujoco: the PD's DAC voltage
  // drives the motor model of the MuJoCo hand (docs/physics.md), so the
  // measured angles lag and are bounded by the motors, unlike the mock's.
  hal_ = "mujoco";
  ASSERT_NO_FATAL_FAILURE(startController(
      173,
      {"--mujoco-model", envOr("SKILLSYNTH_SOURCE_DIR", ".") + "/config/gifu_hand_mujoco.xml"}));
  ASSERT_NO_FATAL_FAILURE(synth(4.0));
  const std::string tape = logPath("tape") + ".csv";
  auto teleop = startTeleop({"--idle-exit", "1", "--record", tape});
  ASSERT_FALSE(HasFailure());
  ASSERT_EQ(runCli("replay", {"mocap-replay", take_, "--to", endpoint_, "--json"}), 0)
      << slurp(logPath("replay"));
  nlohmann::json report;
  ASSERT_NO_FATAL_FAILURE(finishTeleop(*teleop, report));
  EXPECT_EQ(report["result"], "done");
  EXPECT_EQ(report["counters"]["frames"], 121) << report.dump();
  EXPECT_EQ(report["counters"]["non_finite"], 0);
  EXPECT_EQ(report["setpoints_rejected"], 0);
  EXPECT_GT(report["received_to_applied"]["count"].get<int>(), 100) << report.dump();

  // The simulated index finger followed the operator's: its proximal joint
  // swept most of the truth's range and tracked the controller's reference.
  const host::Recording truth = host::readRecording(truth_);
  Eigen::Index truth_col = -1;
  for (std::size_t k = 0; k < truth.columns.size(); ++k) {
    if (truth.columns[k] == "index_prox_rad") {
      truth_col = static_cast<Eigen::Index>(k);
    }
  }
  ASSERT_GE(truth_col, 0);
  const double truth_span =
      truth.values.col(truth_col).maxCoeff() - truth.values.col(truth_col).minCoeff();
  const std::size_t prox = joint("index_prox");
  double lo = 1e9;
  double hi = -1e9;
  double sq = 0.0;
  std::size_t n = 0;
  for (const auto& s : states()) {
    ASSERT_TRUE(std::isfinite(s.position_rad[prox]));
    if (s.safety_state == skillsynth_proto_SAFETY_STATE_ENABLED && s.setpoint_sequence != 0) {
      lo = std::min(lo, s.position_rad[prox]);
      hi = std::max(hi, s.position_rad[prox]);
      const double e = s.position_rad[prox] - s.reference_rad[prox];
      sq += e * e;
      ++n;
    }
  }
  ASSERT_GT(n, 500U);
  const double rms_deg = std::sqrt(sq / static_cast<double>(n)) * 180.0 / M_PI;
  std::cout << "simulated hand: index_prox swept " << hi - lo << " rad of the truth's "
            << truth_span << ", tracking RMS " << rms_deg << " deg over " << n << " states; "
            << report["received_to_applied"].dump() << "\n";
  EXPECT_GT(hi - lo, 0.8 * truth_span) << "measured " << lo << ".." << hi;
  EXPECT_LT(rms_deg, 3.0);
  // The tape teleop sent is the operator's motion (after the ramp-in from
  // the simulated hand's rest posture).
  const host::Recording rec = host::readRecording(tape);
  ASSERT_EQ(rec.sampleCount(), 121U);
  double worst = 0.0;
  for (const char* name : {"index_abd_rad", "index_prox_rad", "index_mid_rad"}) {
    for (std::size_t k = 0; k < rec.columns.size(); ++k) {
      for (std::size_t c = 0; c < truth.columns.size(); ++c) {
        if (rec.columns[k] == name && truth.columns[c] == name) {
          for (Eigen::Index i = 20; i < 121; ++i) {
            worst = std::max(worst, std::abs(rec.values(i, static_cast<Eigen::Index>(k)) -
                                             truth.values(i, static_cast<Eigen::Index>(c))));
          }
        }
      }
    }
  }
  EXPECT_LT(worst, 1e-2);
  // After the stream the finger goes on for at most --extrapolate (3)
  // frames, then is held, and the simulated finger comes to rest there.
  const double last_truth = truth.values(truth.values.rows() - 1, truth_col);
  const dds::State last = states().back();
  std::cout << "at rest: reference " << last.reference_rad[prox] << " measured "
            << last.position_rad[prox] << " truth " << last_truth << "\n";
  EXPECT_NEAR(last.reference_rad[prox], last_truth, 0.1);
  EXPECT_NEAR(last.position_rad[prox], last.reference_rad[prox], 0.01);
}

TEST_F(TeleopFixture, ACsvOfFingertipPositionsDrivesTheMock) {
  // The take's fingertips in the hand frame (no base markers): replayed as
  // a CSV, mapped with --base none, the same joint motion.
  ASSERT_NO_FATAL_FAILURE(startController(174));
  ASSERT_NO_FATAL_FAILURE(synth(4.0));
  const std::string tape = logPath("tape") + ".csv";
  auto teleop = startTeleop({"--base", "none", "--idle-exit", "1", "--record", tape}, tips_);
  ASSERT_FALSE(HasFailure());
  ASSERT_EQ(
      runCli("replay", {"mocap-replay", tips_, "--to", endpoint_, "--occlude", "Index@60:65"}), 0)
      << slurp(logPath("replay"));
  nlohmann::json report;
  ASSERT_NO_FATAL_FAILURE(finishTeleop(*teleop, report));
  EXPECT_EQ(report["counters"]["frames"], 121) << report.dump();
  EXPECT_EQ(report["counters"]["tip_occluded"], 6) << report.dump();
  EXPECT_EQ(report["counters"]["base_occluded"], 0) << report.dump();
  EXPECT_EQ(report["setpoints_rejected"], 0);
  const host::Recording truth = host::readRecording(truth_);
  const host::Recording rec = host::readRecording(tape);
  ASSERT_EQ(rec.sampleCount(), 121U);
  Eigen::Index tc = -1;
  Eigen::Index rc_col = -1;
  for (std::size_t k = 0; k < truth.columns.size(); ++k) {
    tc = truth.columns[k] == "index_prox_rad" ? static_cast<Eigen::Index>(k) : tc;
  }
  for (std::size_t k = 0; k < rec.columns.size(); ++k) {
    rc_col = rec.columns[k] == "index_prox_rad" ? static_cast<Eigen::Index>(k) : rc_col;
  }
  ASSERT_GE(tc, 0);
  ASSERT_GE(rc_col, 0);
  double worst = 0.0;
  for (Eigen::Index i = 10; i < 121; ++i) {
    if (i >= 55 && i <= 75) {
      continue;  // the occlusion (frames 60..65) and the finger's return
    }
    worst = std::max(worst, std::abs(rec.values(i, rc_col) - truth.values(i, tc)));
  }
  EXPECT_LT(worst, 2e-3);
}

TEST_F(TeleopFixture, AnEstopStopsTeleopWithTheReason) {
  ASSERT_NO_FATAL_FAILURE(startController(172));
  ASSERT_NO_FATAL_FAILURE(synth(4.0));
  auto teleop = startTeleop({});
  ASSERT_FALSE(HasFailure());
  ChildProcess replay({cli_binary_, "mocap-replay", take_, "--to", endpoint_, "--loop"},
                      logPath("replay"));
  ASSERT_TRUE(waitState(
      [](const dds::State& s) {
        return s.safety_state == skillsynth_proto_SAFETY_STATE_ENABLED && s.setpoint_sequence != 0;
      },
      std::chrono::seconds(10)));
  EXPECT_TRUE(command(skillsynth_proto_COMMAND_ESTOP).accepted);
  const auto rc = teleop->wait(std::chrono::seconds(10));
  replay.signal(SIGTERM);
  (void)replay.wait(std::chrono::seconds(5));
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 1);
  const nlohmann::json report = lastJson(logPath("teleop"));
  EXPECT_EQ(report["failure"], "estop") << slurp(logPath("teleop"));
}

}  // namespace
}  // namespace skillsynth::test
