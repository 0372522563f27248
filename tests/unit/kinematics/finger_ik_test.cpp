// Gifu finger IK: table nearest neighbour equals brute force, refined round
// trips exact far below a bin, unreachable targets give the closest posture,
// thumb DLS round trips, the full-size table's entry count and memory.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "skillsynth/host/kinematics/chain_ik.hpp"
#include "skillsynth/host/kinematics/finger_ik_table.hpp"
#include "skillsynth/host/kinematics/kinematics_config.hpp"
#include "skillsynth/host/kinematics/robot_ik.hpp"

namespace skillsynth::host::kinematics {
namespace {

const GifuHandKinematics& hand() {
  static const RobotKinematics robot = loadRobotKinematics("config/gifu_hand.yaml");
  return robot.hand;
}

/// A coarse table keeps most tests fast; one test builds the study's size.
const FingerIkTable& smallTable() {
  static const FingerIkTable table(hand().finger, FingerTableResolution{21, 25});
  return table;
}

Eigen::Vector3d randomAngles(const FingerGeometry& g, std::mt19937& rng) {
  Eigen::Vector3d q;
  for (int i = 0; i < 3; ++i) {
    q[i] = std::uniform_real_distribution<double>(g.lower_rad[i], g.upper_rad[i])(rng);
  }
  return q;
}

TEST(FingerModel, JacobianMatchesFiniteDifferences) {
  const FingerGeometry& g = hand().finger;
  const Eigen::Vector3d q(0.2, 0.6, 0.9);
  Eigen::Vector3d tip;
  Eigen::Matrix3d jacobian;
  fingerTipJacobian(g, q, tip, jacobian);
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d qp = q;
    qp[i] += 1e-7;
    EXPECT_LT(((fingerTip(g, qp) - tip) / 1e-7 - jacobian.col(i)).norm(), 1e-6);
  }
  // Straight finger: the tip lies at the summed link lengths along x.
  const double length = g.link_m[0] + g.link_m[1] + g.link_m[2];
  EXPECT_LT((fingerTip(g, Eigen::Vector3d::Zero()) - Eigen::Vector3d(length, 0, 0)).norm(), 1e-15);
}

TEST(FingerTable, NearestEqualsBruteForce) {
  const FingerIkTable& table = smallTable();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coord(-0.11, 0.11);
  for (int trial = 0; trial < 300; ++trial) {
    // Half near the workspace, half anywhere in a box around it.
    const Eigen::Vector3d query =
        trial % 2 == 0 ? fingerTip(table.geometry(), randomAngles(table.geometry(), rng))
                       : Eigen::Vector3d(coord(rng), coord(rng), coord(rng));
    const Eigen::Vector3f qf = query.cast<float>();
    float best = INFINITY;
    for (std::size_t i = 0; i < table.size(); ++i) {
      best = std::min(best, (table.positionOf(i) - qf).squaredNorm());
    }
    double distance = 0.0;
    const std::size_t index = table.nearest(query, &distance);
    // Same distance (ties between equidistant entries may pick either index).
    EXPECT_FLOAT_EQ((table.positionOf(index) - qf).squaredNorm(), best) << "trial " << trial;
    EXPECT_NEAR(distance, std::sqrt(best), 1e-6);
  }
}

TEST(FingerTable, RefinedRoundTripIsExactFarBelowABin) {
  const FingerIkTable& table = smallTable();
  std::mt19937 rng(4);
  for (int trial = 0; trial < 500; ++trial) {
    const Eigen::Vector3d q = randomAngles(table.geometry(), rng);
    const Eigen::Vector3d target = fingerTip(table.geometry(), q);
    const FingerIkResult result = table.solve(target);
    ASSERT_TRUE(result.reachable) << "trial " << trial << " error " << result.error_m;
    // Stated tolerance: 1e-6 m (the table's bins are millimetres apart).
    EXPECT_LT((fingerTip(table.geometry(), result.q_rad) - target).norm(), 1e-6);
    EXPECT_TRUE((result.q_rad.array() >= table.geometry().lower_rad.array() - 1e-12).all());
    EXPECT_TRUE((result.q_rad.array() <= table.geometry().upper_rad.array() + 1e-12).all());
  }
}

TEST(FingerTable, UnreachableTargetGivesTheClosestReachablePosture) {
  const FingerIkTable& table = smallTable();
  const FingerGeometry& g = table.geometry();
  const double length = g.link_m[0] + g.link_m[1] + g.link_m[2];
  // Straight ahead, 20 mm beyond the stretched finger: the closest posture is
  // the straight finger, 20 mm away. It is a singular posture, which the
  // descent approaches only linearly: stated tolerance 20 um.
  const FingerIkResult result = table.solve(Eigen::Vector3d(length + 0.020, 0.0, 0.0));
  EXPECT_FALSE(result.reachable);
  EXPECT_GE(result.error_m, 0.020 - 1e-12);
  EXPECT_NEAR(result.error_m, 0.020, 2e-5);
  EXPECT_LT(result.q_rad.cwiseAbs().maxCoeff(), 0.05);
  // 0.3 rad beyond the abduction limit, at full reach: abduction stops at its
  // limit, and no posture is closer than a dense brute-force sampling says
  // (the refined answer may only beat the grid, by less than its spacing).
  const double a = g.upper_rad[0] + 0.3;
  const Eigen::Vector3d side_target = length * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
  const FingerIkResult side = table.solve(side_target);
  EXPECT_FALSE(side.reachable);
  EXPECT_NEAR(side.q_rad[0], g.upper_rad[0], 1e-6);
  double brute = INFINITY;
  constexpr int kSteps = 200;
  for (int ip = 0; ip <= kSteps; ++ip) {
    for (int im = 0; im <= kSteps; ++im) {
      const Eigen::Vector3d q(g.upper_rad[0],
                              g.lower_rad[1] + ip * (g.upper_rad[1] - g.lower_rad[1]) / kSteps,
                              g.lower_rad[2] + im * (g.upper_rad[2] - g.lower_rad[2]) / kSteps);
      brute = std::min(brute, (fingerTip(g, q) - side_target).norm());
    }
  }
  EXPECT_LE(side.error_m, brute + 1e-9);
  EXPECT_GT(side.error_m, brute - 0.5e-3);
  EXPECT_GT(side.error_m, length * std::sin(0.3) - 1e-9);  // never closer than the limit plane
}

TEST(FingerTable, IterativeFromAFixedSeedAgreesWhereItConverges) {
  const FingerGeometry& g = hand().finger;
  std::mt19937 rng(9);
  int converged = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d target = fingerTip(g, randomAngles(g, rng));
    const FingerIkResult result = solveFingerIterative(g, target, (g.lower_rad + g.upper_rad) / 2);
    if (result.reachable) {
      ++converged;
      EXPECT_LT((fingerTip(g, result.q_rad) - target).norm(), 1e-6);
    }
  }
  EXPECT_GT(converged, 150);
}

TEST(FingerTable, FullSizeTableHasTheStudysEntryCountAndFitsInThirteenMegabytes) {
  const FingerIkTable table(hand().finger, hand().table);
  EXPECT_EQ(table.size(), 567000U);
  EXPECT_LE(table.memoryBytes(), 13U * 1000U * 1000U);
  std::mt19937 rng(12);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d target = fingerTip(table.geometry(), randomAngles(table.geometry(), rng));
    const FingerIkResult result = table.solve(target);
    ASSERT_TRUE(result.reachable);
    // Stated tolerance for the refined answer: 0.05 mm is the benchmark's
    // target; refinement reaches far below it.
    EXPECT_LT(result.error_m, 1e-6);
  }
}

TEST(FingerTable, HandFingersShareTheTableThroughTheirBases) {
  const GifuHandKinematics& h = hand();
  ASSERT_EQ(h.fingers.size(), 4U);
  const FingerIkTable& table = smallTable();
  std::mt19937 rng(2);
  for (const FingerPlacement& finger : h.fingers) {
    const Eigen::Vector3d q = randomAngles(h.finger, rng);
    const Eigen::Vector3d tip_hand = finger.T_hand_finger * fingerTip(h.finger, q);
    const FingerIkResult result = table.solve(finger.T_hand_finger.inverse() * tip_hand);
    ASSERT_TRUE(result.reachable) << finger.name;
    EXPECT_LT((finger.T_hand_finger * fingerTip(h.finger, result.q_rad) - tip_hand).norm(), 1e-6);
  }
}

TEST(FingerTable, AForwardOnlyFingerAgreesWithTheSolvingOneAndBuildsNoTable) {
  static const RobotKinematics robot = loadRobotKinematics("config/gifu_hand.yaml");
  const RobotIk solving(robot, "ring");
  const RobotIk forward_only(robot, "ring", RobotIk::Use::kForwardOnly);
  EXPECT_GT(solving.tableMemoryBytes(), 0U);
  EXPECT_EQ(forward_only.tableMemoryBytes(), 0U);
  EXPECT_EQ(forward_only.jointNames(), solving.jointNames());
  EXPECT_EQ(forward_only.defaultSeed(), solving.defaultSeed());
  std::mt19937 rng(3);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = randomAngles(robot.hand.finger, rng);
    EXPECT_EQ(forward_only.forward(q).translation(), solving.forward(q).translation());
  }
  Target target;
  target.pose.translation() = solving.forward(solving.defaultSeed()).translation();
  EXPECT_THROW((void)forward_only.solve(target, nullptr), std::logic_error);
}

TEST(Thumb, DlsWithLimitsRoundTrip) {
  const DhChain& thumb = hand().thumb;
  ASSERT_EQ(thumb.dof(), 4);
  ChainIkOptions options;
  options.position_only = true;
  const ChainIkSolver solver(thumb, options);
  std::mt19937 rng(6);
  for (int trial = 0; trial < 100; ++trial) {
    JointVector q(4);
    for (int i = 0; i < 4; ++i) {
      q[i] = std::uniform_real_distribution<double>(thumb.lower()[i], thumb.upper()[i])(rng);
    }
    const Eigen::Vector3d target = thumb.forward(q).translation();
    const ChainIkResult result =
        solver.solve(thumb.forward(q), (thumb.lower() + thumb.upper()) / 2);
    ASSERT_TRUE(result.success) << "trial " << trial;
    EXPECT_TRUE(thumb.withinLimits(result.q));
    EXPECT_LT((thumb.forward(result.q).translation() - target).norm(), 1e-6);
  }
}

}  // namespace
}  // namespace skillsynth::host::kinematics
