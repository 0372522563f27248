// The calibration session end to end with real processes over loopback:
// `calibrate --capture --auto` commands the real skillsynth-rt --hal mock
// through the postures over DDS, `mocap-operator` watches those setpoints
// and mimics them with a known map (h = s R g + t), noise, a reaction time,
// a drifting hand and an occluded fingertip, streamed over UDP. The fitted M
// must map held-out fingertips (postures never captured) to the robot's
// within a tolerance; the bad cases (a hand that never holds still, a
// fingertip that stays occluded, no stream, a fit the model cannot make,
// bad input) fail with the reason.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>
#include <utility>

#include "dds_fixture.hpp"
#include "process_log.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/host/calib/calibration_file.hpp"
#include "skillsynth/host/kinematics/kinematics_config.hpp"
#include "skillsynth/host/teleop/calibration_postures.hpp"

namespace skillsynth::test {
namespace {

const std::vector<std::string> kTips = {"--tip",    "thumb=4", "--tip",  "index=5", "--tip",
                                        "middle=6", "--tip",   "ring=7", "--base",  "1,2,3"};

class CaptureFixture : public DdsFixture {
 protected:
  /// Without a controller (the --no-robot cases): the binaries and logs only.
  void withoutController() {
    source_dir_ = envOr("SKILLSYNTH_SOURCE_DIR", ".");
    binary_dir_ = binaryDir();
    cli_binary_ = hostCli();
    ASSERT_TRUE(std::filesystem::exists(cli_binary_)) << cli_binary_ << " not built";
  }
  /// The mock with the description's 0.2 s setpoint watchdog widened to
  /// 1 s, and its overrun and stall faults to what a loaded machine's
  /// sanitizer build does: these tests are about the session, and on this
  /// shared machine at load 8 one stall of a non-RT thread longer than 0.2 s
  /// put the controller in HOLD, and under TSan beside other builds five
  /// overruns in a row made it FAULT (the session then fails, as it should).
  /// The controller's own deadlines are tested in tests/bench/rt_loop.
  void startLenientController(std::uint32_t domain) {
    const std::string source = envOr("SKILLSYNTH_SOURCE_DIR", ".") + "/config/gifu_hand.yaml";
    const std::string copy = binaryDir() + "/tests/integration/dds/calibrate_capture_robot_" +
                             std::to_string(domain) + ".yaml";
    std::string text = slurp(source);
    const std::pair<std::string, std::string> widened[] = {
        {"  setpoint_timeout_s: 0.2", "  setpoint_timeout_s: 1.0"},
        {"  overrun_fault_limit: 5", "  overrun_fault_limit: 1000"},
        {"  stall_fault_s: 0.1", "  stall_fault_s: 1.0"}};
    for (const auto& [key, value] : widened) {
      const auto at = text.find(key);
      ASSERT_NE(at, std::string::npos) << source << " has no '" << key << "'";
      text.replace(at, key.size(), value);
    }
    std::ofstream(copy) << text;
    startController(domain, {}, copy);
  }
  std::unique_ptr<ChildProcess> start(const std::string& name, std::vector<std::string> args) {
    args.insert(args.begin(), cli_binary_);
    return std::make_unique<ChildProcess>(args, logPath(name));
  }
  /// Starts calibrate --capture and waits until it listens; the port it bound
  /// (the tests pass port 0: a free one) is in endpoint_.
  std::unique_ptr<ChildProcess> startCapture(const std::string& name,
                                             const std::vector<std::string>& extra) {
    std::vector<std::string> args = {"calibrate", "--capture", "--auto", "--json"};
    args.insert(args.end(), kTips.begin(), kTips.end());
    args.insert(args.end(), extra.begin(), extra.end());
    auto p = start(name, args);
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while ((endpoint_ = listenedEndpoint(logPath(name))).empty()) {
      if (std::chrono::steady_clock::now() > end || p->wait(std::chrono::milliseconds(50))) {
        ADD_FAILURE() << name << " never listened: " << slurp(logPath(name));
        break;
      }
    }
    return p;
  }
  int finish(ChildProcess& p, const std::string& name) {
    const auto rc = p.wait(std::chrono::seconds(60));
    EXPECT_TRUE(rc.has_value()) << name << " did not end: " << slurp(logPath(name));
    return rc.value_or(-1);
  }
  std::string path(const std::string& what) const { return logPath(what); }
  std::string endpoint_;  // the capture's ADDR:PORT, from its "listening on" line
};

/// A held-out set: random postures inside the limits (not the four
/// captured), the four fingers' tips through FK (g), and the operator's h
/// through the truth's inverse; returns the largest |[h 1] M_fit - g| (mm).
double heldOutErrorMm(const std::string& source_dir, const Eigen::Matrix4d& m_true,
                      const Eigen::Matrix4d& m_fit, double* median_mm) {
  const std::string description = source_dir + "/config/gifu_hand.yaml";
  const auto robot = host::kinematics::loadRobotKinematics(description);
  const hal::RobotConfig config = hal::loadRobotConfig(description);
  std::vector<std::string> names;
  for (const auto& a : config.actuators) {
    names.push_back(a.name);
  }
  const host::teleop::FingertipKinematics fk(robot, {"thumb", "index", "middle", "ring"}, names);
  std::mt19937 rng(11);
  std::vector<double> errors;
  const Eigen::Matrix4d inv = m_true.inverse();
  for (int n = 0; n < 40; ++n) {
    std::vector<double> q;
    for (const auto& a : config.actuators) {
      // The middle 80 % of each range: the captured postures span most of it.
      const double lo = a.limits.position_min_rad, hi = a.limits.position_max_rad;
      q.push_back(
          std::uniform_real_distribution<double>(lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo))(rng));
    }
    for (const Eigen::Vector3d& g : fk.tipsMm(q)) {
      const Eigen::RowVector4d h = g.homogeneous().transpose() * inv;
      const Eigen::RowVector4d g_fit = (h / h[3]) * m_fit;
      errors.push_back((g_fit.head<3>().transpose() / g_fit[3] - g).norm());
    }
  }
  std::sort(errors.begin(), errors.end());
  *median_mm = errors[errors.size() / 2];
  return errors.back();
}

TEST_F(CaptureFixture, AnAutoSessionAgainstTheSyntheticOperatorRecoversTheTrueMap) {
  ASSERT_NO_FATAL_FAILURE(startLenientController(176));
  const std::string calib = path("calib") + ".yaml", truth = path("truth") + ".yaml",
                    pairs = path("pairs") + ".csv";
  std::filesystem::remove(calib);
  auto capture = startCapture(
      "capture", {"--listen", "127.0.0.1:0", "--domain", std::to_string(domain_id_), "--robot",
                  config_.name, "--enable", "--still-frames", "15", "--settle", "0.5", "-o", calib,
                  "--pairs-out", pairs, "--timeout", "20"});
  ASSERT_FALSE(HasFailure());
  // A hand 0.85 times the robot's, turned 8/-6/25 deg and offset; index
  // occluded for 16 frames 2 s in, while the session runs.
  auto op = start(
      "operator",
      {"mocap-operator", "--to", endpoint_, "--domain", std::to_string(domain_id_),
       "--true-rotation-deg", "8,-6,25", "--true-offset-mm", "6,-9,14", "--true-scale", "0.85",
       "--truth-out", truth, "--noise-mm", "0.3", "--occlude", "index@60:75", "--duration", "60"});
  const int rc = finish(*capture, "capture");
  op->signal(SIGTERM);
  (void)op->wait(std::chrono::seconds(5));
  const std::string log = slurp(path("capture"));
  ASSERT_EQ(rc, 0) << log << slurp(path("operator"));
  const nlohmann::json report = lastJson(path("capture"));
  ASSERT_TRUE(report.is_object()) << log;
  EXPECT_EQ(report["result"], "done");
  ASSERT_EQ(report["residuals_mm"].size(), 16U) << report.dump();
  ASSERT_EQ(report["postures"].size(), 4U);
  for (const auto& r : report["residuals_mm"]) {
    EXPECT_LT(r.get<double>(), 1.5) << report.dump();
  }
  EXPECT_LT(report["rms_mm"].get<double>(), 0.8) << report.dump();
  // Every residual printed with its posture and finger.
  EXPECT_NE(log.find("flat/thumb"), std::string::npos) << log;
  EXPECT_NE(log.find("grasp/ring"), std::string::npos) << log;
  EXPECT_EQ(report["tip_occluded"]["index"], 16) << report.dump();
  EXPECT_EQ(report["tip_occluded"]["thumb"], 0) << report.dump();
  EXPECT_EQ(report["bad_packets"], 0);

  // The recovered map against the truth on fingertips it never saw.
  const Eigen::Matrix4d m_true = host::calib::readCalibrationYaml(truth);
  const Eigen::Matrix4d m_fit = host::calib::readCalibrationYaml(calib);
  double median = 0.0;
  const double worst = heldOutErrorMm(source_dir_, m_true, m_fit, &median);
  EXPECT_LT(median, 1.0) << "held-out median " << median << " mm, max " << worst;
  EXPECT_LT(worst, 3.0) << "held-out median " << median << " mm, max " << worst;
  // The identity (no calibration) would be tens of mm off: the test can tell.
  double identity_median = 0.0;
  (void)heldOutErrorMm(source_dir_, m_true, Eigen::Matrix4d::Identity(), &identity_median);
  EXPECT_GT(identity_median, 20.0);
  std::cout << "held-out fingertips: median " << median << " mm, max " << worst
            << " mm (identity: median " << identity_median << " mm)\n";

  // The pairs it wrote are what `calibrate --pairs` fits to the same M.
  const std::string refit = path("refit") + ".yaml";
  auto again = start("refit", {"calibrate", "--pairs", pairs, "-o", refit});
  ASSERT_EQ(finish(*again, "refit"), 0) << slurp(path("refit"));
  EXPECT_LT((host::calib::readCalibrationYaml(refit) - m_fit).cwiseAbs().maxCoeff(), 1e-3);

  // The robot was commanded: the mock ended at the last posture (grasp:
  // index_prox 1.0 rad, thumb_j1 1.2 rad).
  const dds::State last = states().back();
  EXPECT_NEAR(last.position_rad[5], 1.0, 0.05);
  EXPECT_NEAR(last.position_rad[0], 1.2, 0.05);
}

TEST_F(CaptureFixture, ARigidFitOfASmallerHandIsABadFitAndWritesNothing) {
  ASSERT_NO_FATAL_FAILURE(startLenientController(177));
  const std::string calib = path("calib") + ".yaml", postures = path("postures") + ".yaml";
  std::filesystem::remove(calib);
  std::ofstream(postures) << "postures:\n"
                             "  - {name: open, joints: {index_abd: 0.3, ring_abd: -0.3}}\n"
                             "  - name: fist\n"
                             "    say: a loose fist\n"
                             "    joints: {index_prox: 1.2, middle_prox: 1.2, ring_prox: 1.2,"
                             " index_mid: 0.8, middle_mid: 0.8, ring_mid: 0.8, thumb_j1: 1.0}\n";
  auto capture = startCapture(
      "capture", {"--listen", "127.0.0.1:0", "--domain", std::to_string(domain_id_), "--robot",
                  config_.name, "--enable", "--still-frames", "10", "--settle", "0.4", "-o", calib,
                  "--postures", postures, "--model", "rigid", "--timeout", "20"});
  ASSERT_FALSE(HasFailure());
  // 0.7 times the robot's hand: a rigid map without scale cannot fit it.
  auto op =
      start("operator", {"mocap-operator", "--to", endpoint_, "--domain",
                         std::to_string(domain_id_), "--true-scale", "0.7", "--duration", "60"});
  const int rc = finish(*capture, "capture");
  op->signal(SIGTERM);
  (void)op->wait(std::chrono::seconds(5));
  const std::string log = slurp(path("capture"));
  EXPECT_EQ(rc, 1) << log;
  EXPECT_NE(log.find("BAD FIT"), std::string::npos) << log;
  EXPECT_NE(log.find("not written"), std::string::npos) << log;
  const nlohmann::json report = lastJson(path("capture"));
  ASSERT_EQ(report["result"], "bad_fit") << log;
  EXPECT_FALSE(report["bad_pairs"].empty()) << log;
  EXPECT_GT(report["max_mm"].get<double>(), 10.0) << log;
  EXPECT_FALSE(std::filesystem::exists(calib));
}

TEST_F(CaptureFixture, AHandThatNeverHoldsStillTimesOutNamingThePosture) {
  ASSERT_NO_FATAL_FAILURE(withoutController());
  const std::string calib = path("calib") + ".yaml";
  auto capture = startCapture("capture", {"--listen", "127.0.0.1:0", "--no-robot", "--settle", "0",
                                          "--timeout", "2", "-o", calib});
  ASSERT_FALSE(HasFailure());
  auto op = start("operator", {"mocap-operator", "--to", endpoint_, "--no-robot", "--wander-mm",
                               "8", "--duration", "30"});
  const int rc = finish(*capture, "capture");
  op->signal(SIGTERM);
  const std::string log = slurp(path("capture"));
  EXPECT_EQ(rc, 1) << log;
  EXPECT_NE(log.find("posture 1 'flat': the fingertips did not hold still within 2 s (spread"),
            std::string::npos)
      << log;
  EXPECT_EQ(lastJson(path("capture"))["result"], "failed");
  EXPECT_FALSE(std::filesystem::exists(calib));
}

// The hold's --timeout runs from the hold's first marker frame: a stream that
// starts after the timeout (within --wait) still gives the operator the
// whole hold. Before, the clock ran from the posture's start and the session
// failed at once ("no marker packets"); under load a slow start of the
// stream cost the wander test above its stillness window.
TEST_F(CaptureFixture, AStreamThatStartsLateStillGetsTheWholeHold) {
  ASSERT_NO_FATAL_FAILURE(withoutController());
  auto capture =
      startCapture("capture", {"--listen", "127.0.0.1:0", "--no-robot", "--settle", "0",
                               "--timeout", "1", "--wait", "20", "-o", path("calib") + ".yaml"});
  ASSERT_FALSE(HasFailure());
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  auto op =
      start("operator", {"mocap-operator", "--to", endpoint_, "--no-robot", "--duration", "30"});
  const int rc = finish(*capture, "capture");
  op->signal(SIGTERM);
  const std::string log = slurp(path("capture"));
  EXPECT_EQ(rc, 1) << log;
  EXPECT_NE(log.find("captured 'flat'"), std::string::npos) << log;
  // The operator's hand never moves on: the second posture is where it fails.
  EXPECT_NE(log.find("posture 2 "), std::string::npos) << log;
  EXPECT_EQ(log.find("no marker packets"), std::string::npos) << log;
}

TEST_F(CaptureFixture, AFingertipThatStaysOccludedTimesOutNamingIt) {
  ASSERT_NO_FATAL_FAILURE(withoutController());
  auto capture = startCapture("capture", {"--listen", "127.0.0.1:0", "--no-robot", "--settle", "0",
                                          "--timeout", "1.5", "-o", path("calib") + ".yaml"});
  ASSERT_FALSE(HasFailure());
  auto op = start("operator", {"mocap-operator", "--to", endpoint_, "--no-robot", "--occlude",
                               "middle@1:100000", "--duration", "30"});
  const int rc = finish(*capture, "capture");
  op->signal(SIGTERM);
  const std::string log = slurp(path("capture"));
  EXPECT_EQ(rc, 1) << log;
  EXPECT_NE(log.find("posture 1 'flat': the fingertips were not all seen for 30 frames within "
                     "1.5 s (occluded: middle "),
            std::string::npos)
      << log;
}

TEST_F(CaptureFixture, NoStreamAndBadInputFailClearly) {
  ASSERT_NO_FATAL_FAILURE(withoutController());
  auto none = startCapture("none", {"--listen", "127.0.0.1:0", "--no-robot", "--wait", "1", "-o",
                                    path("calib") + ".yaml"});
  EXPECT_EQ(finish(*none, "none"), 1);
  EXPECT_NE(slurp(path("none")).find("no marker packet on " + endpoint_ + " within 1 s (--wait)"),
            std::string::npos)
      << slurp(path("none"));

  const std::string postures = path("postures") + ".yaml";
  std::ofstream(postures) << "postures:\n  - name: over\n    joints: {index_prox: 1.9}\n";
  const auto bad = [&](const std::string& name, std::vector<std::string> args) {
    args.insert(args.begin(), {"calibrate", "--capture", "--auto"});
    auto p = start(name, args);
    EXPECT_EQ(finish(*p, name), 2) << slurp(path(name));
    return slurp(path(name));
  };
  std::vector<std::string> tips = kTips;
  EXPECT_NE(bad("no_output", tips).find("--capture needs -o calib.yaml"), std::string::npos);
  tips.insert(tips.end(), {"-o", path("calib") + ".yaml", "--no-robot"});
  std::vector<std::string> with_postures = tips;
  with_postures.insert(with_postures.end(), {"--postures", postures});
  EXPECT_NE(bad("limits", with_postures)
                .find(postures + ":2: posture 'over': index_prox = 1.9 rad is outside its limits"),
            std::string::npos)
      << slurp(path("limits"));
  EXPECT_NE(bad("no_tips", {"--no-robot", "-o", path("calib") + ".yaml"})
                .find("--tip FINGER=MARKER for each fingertip"),
            std::string::npos);
  std::vector<std::string> twice = tips;
  twice.insert(twice.end(), {"--tip", "index=8"});
  EXPECT_NE(bad("twice", twice).find("--tip: finger 'index' given twice"), std::string::npos);
  std::vector<std::string> enable = tips;
  enable.insert(enable.end(), {"--enable", "--robot", "gifu_hand"});
  EXPECT_NE(bad("enable", enable).find("--enable and --no-robot exclude each other"),
            std::string::npos);
}

}  // namespace
}  // namespace skillsynth::test
