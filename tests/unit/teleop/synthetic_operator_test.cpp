// mocap-operator's synthetic operator: its fingertips, read back in the hand
// frame its base markers define (the teleop path's own fingertipsInHandFrame),
// are s R g + t of the robot's fingertips, and M_true maps them back to g; the
// hand closes on a new target by the first-order lag; a commanded posture is
// acted on only after the reaction time; occluded frames are NaN exactly in
// their range; and a malformed --occlude names the option and the text.

#include "skillsynth/host/teleop/synthetic_operator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/kinematics/kinematics_config.hpp"
#include "skillsynth/host/kinematics/pose.hpp"
#include "skillsynth/host/teleop/hand_fingertips.hpp"

namespace skillsynth::host::teleop {
namespace {

const std::vector<std::string> kFingers = {"thumb", "index", "middle", "ring"};

struct Hand {
  kinematics::RobotKinematics kin = kinematics::loadRobotKinematics("config/gifu_hand.yaml");
  hal::RobotConfig hal = hal::loadRobotConfig("config/gifu_hand.yaml");
  std::vector<std::string> names;
  Hand() {
    for (const auto& a : hal.actuators) {
      names.push_back(a.name);
    }
  }
};

OperatorMap aMap() {
  OperatorMap map;
  map.r =
      kinematics::poseFromRpy(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.2, -0.1, 0.4)).linear();
  map.t_mm = Eigen::Vector3d(12.0, -30.0, 55.0);
  map.scale = 1.15;
  return map;
}

OperatorMotion still() {
  OperatorMotion m;
  m.noise_mm = 0.0;
  m.lag_s = 0.15;
  return m;
}

std::vector<std::uint32_t> tipIds() {
  return {4, 5, 6, 7};
}

TEST(SyntheticOperator, FingertipsInItsHandFrameAreTheMapOfTheRobotsAndMTrueMapsThemBack) {
  const Hand hand;
  const FingertipKinematics fk(hand.kin, kFingers, hand.names);
  std::vector<double> q(hand.names.size(), 0.0);
  q[1] = 0.4;  // some flexion, so the tips are not all on one line
  q[5] = 0.6;
  const OperatorMap map = aMap();
  SyntheticOperator op(fk, map, still(), {}, q);
  const Eigen::Matrix4d m_true = operatorTruth(map).m;
  const std::vector<Eigen::Vector3d> g = fk.tipsMm(q);
  for (const double t : {0.0, 3.7, 41.0}) {  // the hand elsewhere in the room each time
    const MarkerPacket packet = op.frame(1, t, 1.0 / 30, 0);
    ASSERT_EQ(packet.markers.size(), 3U + kFingers.size());
    const HandFingertips tips = fingertipsInHandFrame(packet, {1, 2, 3}, tipIds());
    ASSERT_TRUE(tips.hand_frame);
    for (std::size_t f = 0; f < kFingers.size(); ++f) {
      ASSERT_TRUE(tips.tips_mm[f].has_value());
      const Eigen::Vector3d h = *tips.tips_mm[f];
      // Markers travel as float: a few hundredths of a mm at ~1 m.
      EXPECT_LT((h - (map.scale * map.r * g[f] + map.t_mm)).norm(), 0.05) << kFingers[f];
      Eigen::RowVector4d h1;
      h1 << h.transpose(), 1.0;
      EXPECT_LT(((h1 * m_true).head<3>().transpose() - g[f]).norm(), 0.05) << kFingers[f];
    }
  }
}

TEST(SyntheticOperator, TheHandClosesOnItsTargetByTheFirstOrderLag) {
  const Hand hand;
  const FingertipKinematics fk(hand.kin, kFingers, hand.names);
  SyntheticOperator op(fk, aMap(), still(), {}, std::vector<double>(hand.names.size(), 0.0));
  std::vector<double> target(hand.names.size(), 0.0);
  target[1] = 0.5;
  op.setTarget(target);
  const double dt = 1.0 / 30;
  for (int n = 1; n <= 9; ++n) {  // 0.3 s, two lag constants
    (void)op.frame(static_cast<std::uint32_t>(n), n * dt, dt, 0);
  }
  EXPECT_NEAR(op.posture()[1], 0.5 * (1.0 - std::exp(-0.3 / 0.15)), 1e-9);
  EXPECT_DOUBLE_EQ(op.posture()[2], 0.0);
}

TEST(SyntheticOperator, OccludedMarkersAreNanInTheirFramesOnly) {
  const Hand hand;
  const FingertipKinematics fk(hand.kin, kFingers, hand.names);
  const std::vector<std::string> markers = {"Hand top", "Hand right", "Hand left", "thumb",
                                            "index",    "middle",     "ring"};
  SyntheticOperator op(fk, aMap(), still(), {parseOcclusion("index@3:5", markers)},
                       std::vector<double>(hand.names.size(), 0.0));
  for (std::uint32_t frame = 1; frame <= 7; ++frame) {
    const MarkerPacket p = op.frame(frame, frame / 30.0, 1.0 / 30, 0);
    EXPECT_EQ(std::isnan(p.markers[4].x_mm), frame >= 3 && frame <= 5) << "frame " << frame;
    EXPECT_FALSE(std::isnan(p.markers[3].x_mm));
    EXPECT_EQ(p.markers[4].id, 5U);
  }
}

TEST(SyntheticOperator, AMalformedOcclusionNamesTheOptionAndTheText) {
  const std::vector<std::string> markers = {"Hand top", "thumb"};
  const MarkerOcclusion base = parseOcclusion("Hand top@10:20", markers);
  EXPECT_EQ(base.marker, 0U);
  EXPECT_EQ(base.first, 10U);
  EXPECT_EQ(base.last, 20U);
  for (const char* text : {"thumb", "thumb@3", "thumb:3@4", "pinky@1:2", "thumb@a:2", "thumb@1:"}) {
    try {
      (void)parseOcclusion(text, markers);
      ADD_FAILURE() << text << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--occlude: expected FINGER@FIRST:LAST"),
                std::string::npos);
      EXPECT_NE(std::string(e.what()).find("got '" + std::string(text) + "'"), std::string::npos);
    }
  }
}

TEST(ReactionDelay, ActsOnTheLatestPostureOldEnoughAndNeverEarlier) {
  ReactionDelay delay(0.3);
  const auto ms = [](int v) { return static_cast<std::int64_t>(v) * 1'000'000; };
  delay.push(ms(0), {1.0});
  delay.push(ms(100), {2.0});
  delay.push(ms(200), {3.0});
  EXPECT_FALSE(delay.due(ms(299)).has_value());
  EXPECT_EQ(delay.due(ms(300)), (std::vector<double>{1.0}));
  EXPECT_EQ(delay.due(ms(550)), (std::vector<double>{3.0}));  // 2.0 passed over
  EXPECT_FALSE(delay.due(ms(900)).has_value());
}

}  // namespace
}  // namespace skillsynth::host::teleop
