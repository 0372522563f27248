// The calibration session's pairs: the built-in postures' forward kinematics
// against a known map give pairs the fit recovers exactly; the pair CSV
// round-trips through `calibrate --pairs`' reader; the posture file is
// checked against the robot (unknown joint, out of limits, bad YAML, by line).

#include "skillsynth/host/teleop/capture_pairs.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <sstream>

#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/host/calib/calibration_file.hpp"
#include "skillsynth/host/calib/point_fit.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/kinematics/kinematics_config.hpp"
#include "skillsynth/host/teleop/calibration_postures.hpp"

namespace skillsynth::host::teleop {
namespace {

struct Robot {
  kinematics::RobotKinematics kin = kinematics::loadRobotKinematics("config/gifu_hand.yaml");
  hal::RobotConfig hal = hal::loadRobotConfig("config/gifu_hand.yaml");
  std::vector<std::string> names;
  std::vector<JointLimit> limits;
  Robot() {
    for (const auto& a : hal.actuators) {
      names.push_back(a.name);
      limits.push_back({a.limits.position_min_rad, a.limits.position_max_rad, 1.0});
    }
  }
};

const std::vector<std::string> kFingers = {"thumb", "index", "middle", "ring"};

/// h = s R g + t of every built-in posture's fingertips.
std::vector<CapturedPosture> capture(const Robot& r, const Eigen::Matrix3d& rot,
                                     const Eigen::Vector3d& t, double s) {
  const FingertipKinematics fk(r.kin, kFingers, r.names);
  std::vector<CapturedPosture> out;
  for (const auto& p : defaultCalibrationPostures()) {
    CapturedPosture c;
    c.name = p.name;
    c.g_mm = fk.tipsMm(postureVector(p, r.names, r.limits, "built-in"));
    for (const auto& g : c.g_mm) {
      c.h_mm.emplace_back(s * rot * g + t);
    }
    c.frames = 30;
    c.spread_mm = 1.5;
    out.push_back(std::move(c));
  }
  return out;
}

TEST(CapturePairs, BuiltInPosturesGiveSixteenPairsTheAffineFitInvertsExactly) {
  const Robot r;
  const Eigen::Matrix3d rot = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()))
                                  .toRotationMatrix();
  const Eigen::Vector3d t(12.0, -7.0, 30.0);
  const auto captured = capture(r, rot, t, 0.9);
  const CapturePairs pairs = assemblePairs(captured, kFingers);
  ASSERT_EQ(pairs.pairs.h_mm.rows(), 16);
  EXPECT_EQ(pairs.labels.front(), "flat/thumb");
  EXPECT_EQ(pairs.labels[5], "spread/index");
  EXPECT_EQ(pairs.labels.back(), "grasp/ring");
  // Flat: the straight index finger's tip is its base plus the three links
  // (95 + 105 cos 0.08, 28 + 105 sin 0.08, 0) mm.
  EXPECT_NEAR(pairs.pairs.g_mm(1, 0), 95.0 + 105.0 * std::cos(0.08), 1e-9);
  EXPECT_NEAR(pairs.pairs.g_mm(1, 1), 28.0 + 105.0 * std::sin(0.08), 1e-9);
  const calib::FitResult fit = calib::fitCalibration(pairs.pairs.h_mm, pairs.pairs.g_mm);
  EXPECT_LT(fit.max_mm, 1e-9);
  // The map back: g = R' (h - t) / s.
  const Eigen::Vector3d h(50.0, 20.0, -10.0);
  const Eigen::RowVector4d g = h.homogeneous().transpose() * fit.m;
  const Eigen::Vector3d want = rot.transpose() * (h - t) / 0.9;
  EXPECT_NEAR((g.head<3>().transpose() - want).norm(), 0.0, 1e-9);
  EXPECT_GT(fit.planarity, 0.05) << "the built-in postures should be far from coplanar";
}

TEST(CapturePairs, ThePairCsvIsWhatCalibratePairsReads) {
  const Robot r;
  const auto captured = capture(r, Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 2, 3), 1.0);
  const std::string csv = formatPairsCsv(captured, kFingers);
  std::istringstream in(csv);
  const calib::PointPairs read = calib::parsePointPairs(in, "pairs.csv");
  const CapturePairs pairs = assemblePairs(captured, kFingers);
  ASSERT_EQ(read.h_mm.rows(), 16);
  EXPECT_LT((read.h_mm - pairs.pairs.h_mm).cwiseAbs().maxCoeff(), 1e-4);  // 4 decimals
  EXPECT_LT((read.g_mm - pairs.pairs.g_mm).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_NE(csv.find("# posture 3: claw\n"), std::string::npos);
  EXPECT_NE(csv.find("# finger 2: index\n"), std::string::npos);
  // The first data row is posture 1, finger 1, 30 frames, spread 1.5.
  EXPECT_NE(csv.find("\n1,1,"), std::string::npos);
  EXPECT_NE(csv.find(",30,1.500\n"), std::string::npos);
}

TEST(CapturePairs, AFingerCountMismatchIsRefused) {
  CapturedPosture c;
  c.name = "odd";
  c.h_mm = {Eigen::Vector3d::Zero()};
  c.g_mm = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  EXPECT_THROW((void)assemblePairs({c}, {"index"}), std::invalid_argument);
  EXPECT_THROW((void)formatPairsCsv({c}, {"index"}), std::invalid_argument);
}

TEST(CalibrationPostures, BuiltInPosturesAreInsideTheGifuLimits) {
  const Robot r;
  const auto postures = defaultCalibrationPostures();
  ASSERT_EQ(postures.size(), 4U);
  for (const auto& p : postures) {
    EXPECT_NO_THROW((void)postureVector(p, r.names, r.limits, "built-in")) << p.name;
    EXPECT_FALSE(p.say.empty());
  }
}

TEST(CalibrationPostures, AFileIsReadAndItsErrorsNameTheLine) {
  const Robot r;
  const auto ok = parseCalibrationPostures(
      "postures:\n  - name: a\n    say: make a fist\n    joints: {index_prox: 1.2, thumb_j1: 0.5}\n"
      "  - name: b\n    joints: {index_abd: -0.3}\n",
      "p.yaml");
  ASSERT_EQ(ok.size(), 2U);
  EXPECT_EQ(ok[0].say, "make a fist");
  EXPECT_EQ(ok[1].line, 5U);
  const auto q = postureVector(ok[0], r.names, r.limits, "p.yaml");
  EXPECT_EQ(q[0], 0.5);  // thumb_j1
  EXPECT_EQ(q[5], 1.2);  // index_prox
  EXPECT_EQ(q[6], 0.0);  // not listed

  const auto message = [&](const std::string& text) {
    try {
      const auto ps = parseCalibrationPostures(text, "p.yaml");
      for (const auto& p : ps) {
        (void)postureVector(p, r.names, r.limits, "p.yaml");
      }
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("postures:\n  - name: a\n    joints: {index_prox: 2.0}\n"),
            "p.yaml:2: posture 'a': index_prox = 2 rad is outside its limits [-0.17, 1.57]");
  EXPECT_EQ(message("postures:\n  - name: a\n    joints: {index_knuckle: 0.1}\n"),
            "p.yaml:2: posture 'a': no joint 'index_knuckle' on this robot");
  EXPECT_EQ(message("postures:\n  - name: a\n    joints: {index_prox: x}\n"),
            "p.yaml:3: posture 'a': joints.index_prox is not a number");
  EXPECT_EQ(message("postures:\n  - name: a\n    joints: {index_prox: 0}\n  - name: a\n"
                    "    joints: {index_prox: 0}\n"),
            "p.yaml:4: posture 'a' given twice");
  EXPECT_EQ(message("postures:\n  - name: a\n    pose: {}\n"),
            "p.yaml:3: unknown key 'pose' (expected name, say, joints)");
  EXPECT_EQ(message("postures: []\n"), "p.yaml:1: no postures");
  EXPECT_EQ(message("- a\n"), "p.yaml:1: expected 'postures:', a list of {name, say, joints}");
}

}  // namespace
}  // namespace skillsynth::host::teleop
