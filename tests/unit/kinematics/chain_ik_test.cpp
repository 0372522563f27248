// Numerical IK on YAML chains: iiwa 7/14 pose round trips from random starts,
// the UR chains through the same solver, limits respected, unreachable targets
// reported as failures.
#include "skillsynth/host/kinematics/chain_ik.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "skillsynth/host/kinematics/kinematics_config.hpp"

namespace skillsynth::host::kinematics {
namespace {

JointVector randomInLimits(const DhChain& chain, std::mt19937& rng, double margin) {
  JointVector q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const double lo = std::max(chain.lower()[i], -3.0) + margin;
    const double hi = std::min(chain.upper()[i], 3.0) - margin;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

class ChainIkTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ChainIkTest, PoseRoundTripFromAFixedSeed) {
  const RobotKinematics robot = loadRobotKinematics("config/" + GetParam() + ".yaml");
  const DhChain& chain = robot.chain;
  ChainIkOptions options;
  const ChainIkSolver solver(chain, options);
  std::mt19937 rng(11);
  int solved = 0;
  constexpr int kTrials = 60;
  for (int trial = 0; trial < kTrials; ++trial) {
    const JointVector q_true = randomInLimits(chain, rng, 0.1);
    const Pose target = chain.forward(q_true);
    const ChainIkResult result = solver.solve(target, JointVector::Zero(chain.dof()));
    ASSERT_TRUE(chain.withinLimits(result.q)) << "trial " << trial;
    if (result.success) {
      ++solved;
      const Pose back = chain.forward(result.q);
      // Stated tolerance: 1e-6 m and 1e-6 rad (the solver's success criterion).
      EXPECT_LT((back.translation() - target.translation()).norm(), 1e-6);
      EXPECT_LT(rotationDistance(back.linear(), target.linear()), 1e-6);
    }
  }
  // Reachable by construction: restarts must find every one.
  EXPECT_EQ(solved, kTrials);
}

TEST_P(ChainIkTest, PositionOnlyRoundTrip) {
  const RobotKinematics robot = loadRobotKinematics("config/" + GetParam() + ".yaml");
  ChainIkOptions options;
  options.position_only = true;
  const ChainIkSolver solver(robot.chain, options);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 30; ++trial) {
    const Pose target = robot.chain.forward(randomInLimits(robot.chain, rng, 0.1));
    const ChainIkResult result = solver.solve(target, JointVector::Zero(robot.chain.dof()));
    ASSERT_TRUE(result.success) << "trial " << trial;
    EXPECT_LT((robot.chain.forward(result.q).translation() - target.translation()).norm(), 1e-6);
  }
}

INSTANTIATE_TEST_SUITE_P(YamlChains, ChainIkTest,
                         ::testing::Values("iiwa7", "iiwa14", "ur5", "ur10e"));

TEST(ChainIk, UnreachableTargetFailsWithTheBestEffortInsideLimits) {
  const RobotKinematics robot = loadRobotKinematics("config/iiwa7.yaml");
  ChainIkOptions options;
  options.max_restarts = 3;
  const ChainIkSolver solver(robot.chain, options);
  const Pose far = poseFromRotationVector(Eigen::Vector3d(2.0, 0.0, 0.5), Eigen::Vector3d::Zero());
  const ChainIkResult result = solver.solve(far, JointVector::Zero(7));
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.attempts, 4);
  EXPECT_TRUE(robot.chain.withinLimits(result.q));
  // The iiwa 7 reaches 0.4 + 0.4 + 0.126 m from its shoulder at z = 0.34:
  // the target is at least 2.0 - 0.926 m away from any reachable point.
  EXPECT_GT(result.position_error_m, std::hypot(2.0, 0.5 - 0.34) - 0.926 - 1e-3);
}

TEST(ChainFk, Iiwa7StraightUpReachesTheSumOfItsLinks) {
  const RobotKinematics robot = loadRobotKinematics("config/iiwa7.yaml");
  const Pose p = robot.chain.forward(JointVector::Zero(7));
  EXPECT_NEAR(p.translation().norm(), 0.34 + 0.4 + 0.4 + 0.126, 1e-12);
  EXPECT_NEAR(p.translation().z(), 1.266, 1e-12);
}

TEST(ChainFk, JacobianMatchesFiniteDifferences) {
  const RobotKinematics robot = loadRobotKinematics("config/iiwa14.yaml");
  JointVector q(7);
  q << 0.1, 0.5, -0.3, -1.2, 0.4, 0.8, -0.2;
  Pose tip;
  ChainJacobian jacobian;
  robot.chain.forwardWithJacobian(q, tip, jacobian);
  const double h = 1e-7;
  for (int i = 0; i < 7; ++i) {
    JointVector qp = q;
    qp[i] += h;
    const Pose moved = robot.chain.forward(qp);
    const Eigen::Vector3d dp = (moved.translation() - tip.translation()) / h;
    const Eigen::Vector3d dw = rotationVector(moved.linear() * tip.linear().transpose()) / h;
    EXPECT_LT((dp - jacobian.block<3, 1>(0, i)).norm(), 1e-5) << "joint " << i;
    EXPECT_LT((dw - jacobian.block<3, 1>(3, i)).norm(), 1e-5) << "joint " << i;
  }
}

}  // namespace
}  // namespace skillsynth::host::kinematics
