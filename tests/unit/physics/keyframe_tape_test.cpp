// The keyframe tape of swap-search: a 30 Hz loop whose kicks are the ones
// prepare finds, and whose parameters reach the tape.

#include "skillsynth/host/physics/keyframe_tape.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/physics/wave_gait.hpp"
#include "skillsynth/host/traj/kicks.hpp"
#include "test_dirs.hpp"

namespace {

namespace physics = skillsynth::host::physics;

const std::string kRobot = std::string(skillsynth::test::sourceDir()) + "/config/gifu_hand.yaml";
constexpr double kDeg = std::numbers::pi / 180.0;

TEST(KeyframeTape, ThirtyHertzLoopWithEveryActuator) {
  const auto robot = skillsynth::hal::loadRobotConfig(kRobot);
  const auto rec = physics::keyframeTape(physics::initialKeyframes(), 7.5, robot, "test");
  EXPECT_EQ(rec.sampleCount(), 225U);
  EXPECT_EQ(rec.jointCount(), 16U);
  EXPECT_EQ(rec.columns[5], "index_prox_deg");
  EXPECT_NEAR(rec.t_s[1], 1.0 / 30.0, 1e-12);
  const auto rad = skillsynth::host::valuesRad(rec);
  // The thumb holds 0; the loop wraps without a jump on the smooth joints.
  EXPECT_DOUBLE_EQ(rad.col(0).cwiseAbs().maxCoeff(), 0.0);
  const Eigen::Index last = rad.rows() - 1;
  EXPECT_LT(std::abs(rad(last, 6) - rad(0, 6)), 3.0 * kDeg);  // index_mid, no kick
}

TEST(KeyframeTape, KicksAreWhatPrepareDetects) {
  const auto robot = skillsynth::hal::loadRobotConfig(kRobot);
  Eigen::VectorXd x = physics::initialKeyframes();
  x[physics::KeyframeLayout::kickAmplitude(2)] = 0.15;  // ring_prox
  x[physics::KeyframeLayout::kickInstant(2)] = 0.4;     // 3.0 s into 7.5 s
  x[physics::KeyframeLayout::kickAmplitude(0)] = 0.02;  // below the threshold: no kick
  x[physics::KeyframeLayout::kickAmplitude(1)] = -0.12;
  x[physics::KeyframeLayout::kickInstant(1)] = 0.8;
  x[physics::KeyframeLayout::kickAmplitude(3)] = 0.0;
  const auto rec = physics::keyframeTape(x, 7.5, robot, "test");
  skillsynth::host::traj::KickDetection detection;
  detection.threshold_rad = 4.5 * kDeg;  // prepare's default
  detection.rate_hz = 30.0;
  const auto kicks =
      skillsynth::host::traj::detectKicks(skillsynth::host::valuesRad(rec), detection);
  ASSERT_EQ(kicks.size(), 2U);
  EXPECT_EQ(rec.columns[static_cast<std::size_t>(kicks[0].joint)], "ring_prox_deg");
  EXPECT_EQ(kicks[0].sample, 90);  // 0.4 x 225
  EXPECT_NEAR(kicks[0].amplitudeRad(), 0.15, 0.02);
  EXPECT_EQ(rec.columns[static_cast<std::size_t>(kicks[1].joint)], "middle_prox_deg");
  EXPECT_NEAR(kicks[1].amplitudeRad(), -0.12, 0.02);
}

TEST(KeyframeTape, KeyframeAnglesAndTimingReachTheTape) {
  const auto robot = skillsynth::hal::loadRobotConfig(kRobot);
  Eigen::VectorXd x = physics::initialKeyframes();
  for (int j = 0; j < physics::kKicks; ++j) {
    x[physics::KeyframeLayout::kickAmplitude(j)] = 0.0;
  }
  x[physics::KeyframeLayout::angle(2, 8)] = 1.2;  // ring_mid at keyframe 2
  x[physics::KeyframeLayout::timing(2)] = 0.2;    // at (2 + 0.2) x 7.5 / 4 = 4.125 s
  const auto rad = skillsynth::host::valuesRad(physics::keyframeTape(x, 7.5, robot, "test"));
  // Spline through the keyframe: at its time (sample 123.75) the angle is the keyframe's.
  EXPECT_NEAR(0.25 * rad(123, 12) + 0.75 * rad(124, 12), 1.2, 0.01);
  EXPECT_THROW((void)physics::keyframeTape(Eigen::VectorXd::Zero(3), 7.5, robot, "t"),
               std::invalid_argument);
}

TEST(KeyframeTape, ParametersTravelInTheTapeAndBack) {
  const auto robot = skillsynth::hal::loadRobotConfig(kRobot);
  Eigen::VectorXd x = physics::initialKeyframes();
  x[7] = 0.123456789012345;
  const auto rec = physics::keyframeTape(x, 7.5, robot, "test");
  const std::string path = ::testing::TempDir() + "/keyframe_params.csv";
  skillsynth::host::writeRecording(path, rec);
  const Eigen::VectorXd back = physics::keyframeParams(skillsynth::host::readRecording(path), path);
  ASSERT_EQ(back.size(), x.size());
  EXPECT_EQ((back - x).cwiseAbs().maxCoeff(), 0.0);
  skillsynth::host::Recording plain = rec;
  plain.comments.clear();
  EXPECT_THROW((void)physics::keyframeParams(plain, "plain.csv"), skillsynth::host::InputError);
}

/// A shipped tape of config/tapes/ and the keyframe parameters in its comments.
struct ShippedTape {
  skillsynth::host::Recording recording;
  Eigen::VectorXd params;
};

ShippedTape shippedTape(const std::string& name) {
  const std::string path = std::string(skillsynth::test::sourceDir()) + "/config/tapes/" + name;
  ShippedTape t{skillsynth::host::readRecording(path), {}};
  t.params = physics::keyframeParams(t.recording, name);
  return t;
}

/// Its samples are the tape its parameters make, so `swap-search --from` it
/// starts from exactly the tape the bench judged.
void expectSamplesFromItsParameters(const ShippedTape& t) {
  const auto robot = skillsynth::hal::loadRobotConfig(kRobot);
  const auto made =
      skillsynth::host::valuesRad(physics::keyframeTape(t.params, 7.5, robot, "test"));
  const auto shipped = skillsynth::host::valuesRad(t.recording);
  ASSERT_EQ(made.rows(), shipped.rows());
  ASSERT_EQ(made.cols(), shipped.cols());
  EXPECT_LT((made - shipped).cwiseAbs().maxCoeff(), 1e-9);
}

// The target-A tape (session 10) is swap_placed.csv's parameters with two
// changed by hand, and its samples are what those parameters make.
TEST(KeyframeTape, TheTargetATapeIsSwapPlacedWithTwoParametersChanged) {
  const ShippedTape placed = shippedTape("swap_placed.csv");
  const ShippedTape a = shippedTape("swap_placed_a.csv");
  ASSERT_EQ(a.params.size(), physics::KeyframeLayout::dimension());
  Eigen::VectorXd d = a.params - placed.params;
  const int index_prox_0 = physics::KeyframeLayout::angle(0, 1);
  const int ring_abd_3 = physics::KeyframeLayout::angle(3, 6);
  EXPECT_NEAR(d[index_prox_0], -0.12, 1e-12);
  EXPECT_NEAR(d[ring_abd_3], -0.06, 1e-12);
  d[index_prox_0] = 0.0;
  d[ring_abd_3] = 0.0;
  EXPECT_EQ(d.cwiseAbs().maxCoeff(), 0.0);
  expectSamplesFromItsParameters(a);
}

// Target A's margin (session 11): swap_placed_a.csv's parameters with one
// changed, keyframe 0's ring abduction, and its samples are those
// parameters' tape, as for swap_placed_a.csv.
TEST(KeyframeTape, TheTargetAMarginTapeIsSwapPlacedAWithTheRingAbductionChanged) {
  const ShippedTape a = shippedTape("swap_placed_a.csv");
  const ShippedTape a2 = shippedTape("swap_placed_a2.csv");
  ASSERT_EQ(a2.params.size(), physics::KeyframeLayout::dimension());
  Eigen::VectorXd d = a2.params - a.params;
  const int ring_abd_0 = physics::KeyframeLayout::angle(0, 6);
  EXPECT_NEAR(d[ring_abd_0], -0.05, 1e-12);
  EXPECT_NEAR(a2.params[ring_abd_0], -0.2135, 1e-4);
  d[ring_abd_0] = 0.0;
  EXPECT_EQ(d.cwiseAbs().maxCoeff(), 0.0);
  expectSamplesFromItsParameters(a2);
}

}  // namespace

// The wave family: ten parameters become a keyframe point whose groups move
// as the formula says.
TEST(WaveGait, TenParametersMakeTheKeyframesOfTheFormula) {
  Eigen::VectorXd w = physics::waveStart();
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
  physics::waveBounds(lower, upper);
  EXPECT_TRUE((w.array() >= lower.array()).all() && (w.array() <= upper.array()).all());
  w[physics::WaveLayout::kTheta] = 0.5;
  w[physics::WaveLayout::kInnerPhase] = 0.0;
  const Eigen::VectorXd x = physics::waveKeyframes(w);
  ASSERT_EQ(x.size(), physics::KeyframeLayout::dimension());
  using L = physics::KeyframeLayout;
  const double p0 = w[physics::WaveLayout::kProx0];
  const double pa = w[physics::WaveLayout::kProxAmp];
  // Keyframe 0: the index group at the top of its cycle, the little group
  // half a period behind, at the bottom.
  EXPECT_NEAR(x[L::angle(0, 1)], p0 + pa, 1e-12);   // index_prox
  EXPECT_NEAR(x[L::angle(0, 4)], p0 + pa, 1e-12);   // middle_prox
  EXPECT_NEAR(x[L::angle(0, 10)], p0 - pa, 1e-12);  // little_prox
  EXPECT_NEAR(x[L::angle(1, 1)], p0, 1e-12);        // a quarter period on
  for (int j = 0; j < physics::kKicks; ++j) {
    EXPECT_DOUBLE_EQ(x[L::kickAmplitude(j)], w[physics::WaveLayout::kKick]);
    EXPECT_DOUBLE_EQ(x[L::kickInstant(j)], (j + 0.5) / 4);
  }
  EXPECT_THROW((void)physics::waveKeyframes(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}
