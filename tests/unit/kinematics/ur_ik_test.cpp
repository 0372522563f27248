// UR closed form: FK(IK(x)) = x for every solution, IK(FK(q)) contains q,
// nearest-to-seed selection, on all five UR descriptions in config/.
#include "skillsynth/host/kinematics/ur_ik.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "skillsynth/host/kinematics/kinematics_config.hpp"

namespace skillsynth::host::kinematics {
namespace {

constexpr double kPi = 3.141592653589793;

double angleDistance(const UrJoints& a, const UrJoints& b) {
  double worst = 0.0;
  for (int i = 0; i < 6; ++i) {
    worst = std::max(worst, std::abs(std::remainder(a[i] - b[i], 2.0 * kPi)));
  }
  return worst;
}

class UrIkTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { robot_ = loadRobotKinematics("config/" + GetParam() + ".yaml"); }
  RobotKinematics robot_;
};

TEST_P(UrIkTest, EverySolutionReproducesThePoseAndOneIsTheOriginal) {
  ASSERT_EQ(robot_.model, KinematicsModel::kUr);
  const UrKinematics ur(robot_.chain);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    UrJoints q;
    for (int i = 0; i < 6; ++i) {
      q[i] = angle(rng);
    }
    if (std::abs(std::sin(q[4])) < 0.05) {
      continue;  // wrist singular: q6 is not unique, checked separately
    }
    const Pose target = robot_.chain.forward(q);
    const UrSolutions all = ur.solveAll(target);
    ASSERT_GE(all.count, 2) << "trial " << trial;
    double closest = INFINITY;
    for (int k = 0; k < all.count; ++k) {
      const Pose back = robot_.chain.forward(all.q[static_cast<std::size_t>(k)]);
      // Stated tolerance: 1e-9 m and 1e-9 rad (double round-off).
      EXPECT_LT((back.translation() - target.translation()).norm(), 1e-9) << "trial " << trial;
      EXPECT_LT(rotationDistance(back.linear(), target.linear()), 1e-9) << "trial " << trial;
      closest = std::min(closest, angleDistance(all.q[static_cast<std::size_t>(k)], q));
    }
    EXPECT_LT(closest, 1e-8) << "trial " << trial;
    ++checked;
  }
  EXPECT_GT(checked, 250);
}

TEST_P(UrIkTest, GenericPoseHasEightSolutions) {
  const UrKinematics ur(robot_.chain);
  UrJoints q;
  q << 0.3, -1.2, 1.1, -0.4, 1.2, 0.5;
  EXPECT_EQ(ur.solveAll(robot_.chain.forward(q)).count, 8);
}

TEST_P(UrIkTest, NearestToSeedReturnsTheSeedBranchAndRespectsLimits) {
  const UrKinematics ur(robot_.chain);
  UrJoints q;
  q << 4.0, -1.2, 1.1, -0.4, 1.2, -5.0;  // beyond +-pi: whole turns must be kept
  const auto nearest = ur.solveNearest(robot_.chain.forward(q), q + UrJoints::Constant(0.01));
  ASSERT_TRUE(nearest.has_value());
  EXPECT_LT((*nearest - q).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_TRUE(robot_.chain.withinLimits(*nearest));
}

TEST_P(UrIkTest, UnreachablePoseHasNoSolution) {
  const UrKinematics ur(robot_.chain);
  const Pose far = poseFromRotationVector(Eigen::Vector3d(3.0, 0.0, 0.5), Eigen::Vector3d::Zero());
  EXPECT_EQ(ur.solveAll(far).count, 0);
  EXPECT_FALSE(ur.solveNearest(far, UrJoints::Zero()).has_value());
}

TEST_P(UrIkTest, SingularWristStillReproducesThePose) {
  const UrKinematics ur(robot_.chain);
  UrJoints q;
  q << 0.2, -1.0, 1.3, 0.4, 0.0, 0.7;
  const Pose target = robot_.chain.forward(q);
  const UrSolutions all = ur.solveAll(target, 0.7);
  ASSERT_GT(all.count, 0);
  for (int k = 0; k < all.count; ++k) {
    const Pose back = robot_.chain.forward(all.q[static_cast<std::size_t>(k)]);
    EXPECT_LT((back.translation() - target.translation()).norm(), 1e-9);
    EXPECT_LT(rotationDistance(back.linear(), target.linear()), 1e-7);
  }
}

TEST_P(UrIkTest, BaseAndToolTransformsAreHonoured) {
  // The configs place base and tool at the identity, which the solver skips;
  // this covers the path that maps the target into the DH frames first.
  const DhChain moved(
      robot_.chain.joints(),
      poseFromRpy(Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(0.1, 0.2, -0.3)),
      poseFromRpy(Eigen::Vector3d(0.0, 0.01, 0.05), Eigen::Vector3d(0.0, 0.0, 0.5)));
  const UrKinematics ur(moved);
  UrJoints q;
  q << 0.3, -1.2, 1.1, -0.4, 1.2, 0.5;
  const Pose target = moved.forward(q);
  const UrSolutions all = ur.solveAll(target);
  ASSERT_EQ(all.count, 8);
  double closest = INFINITY;
  for (int k = 0; k < all.count; ++k) {
    const Pose back = moved.forward(all.q[static_cast<std::size_t>(k)]);
    EXPECT_LT((back.translation() - target.translation()).norm(), 1e-9);
    EXPECT_LT(rotationDistance(back.linear(), target.linear()), 1e-9);
    closest = std::min(closest, angleDistance(all.q[static_cast<std::size_t>(k)], q));
  }
  EXPECT_LT(closest, 1e-8);
}

INSTANTIATE_TEST_SUITE_P(AllUrArms, UrIkTest,
                         ::testing::Values("ur3", "ur5", "ur10", "ur5e", "ur10e"));

TEST(UrFk, Ur5ZeroPoseMatchesTheDhTable) {
  // At q = 0 the UR5 is stretched along -x (a2 + a3 = -0.81725 m), the flange
  // offset by d4 along -y... in DH terms: x = a2 + a3, y = -(d4 + d6), z = d1 - d5.
  const RobotKinematics robot = loadRobotKinematics("config/ur5.yaml");
  const Pose p = robot.chain.forward(JointVector::Zero(6));
  EXPECT_NEAR(p.translation().x(), -0.425 - 0.39225, 1e-12);
  EXPECT_NEAR(p.translation().y(), -(0.10915 + 0.0823), 1e-12);
  EXPECT_NEAR(p.translation().z(), 0.089159 - 0.09465, 1e-12);
}

}  // namespace
}  // namespace skillsynth::host::kinematics
