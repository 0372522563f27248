// Embodiment mapping: the map, the mean filter, the capsule model, the
// objective's terms, and mapping a real mocap segment onto UR5, UR10 and iiwa7.

#include "skillsynth/host/learn/embodiment.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/learn/capsule_model.hpp"
#include "skillsynth/host/learn/hand_pose_trajectory.hpp"
#include "test_dirs.hpp"

namespace skillsynth::host::learn {
namespace {

std::string sourceFile(const std::string& relative) {
  return std::string(skillsynth::test::sourceDir()) + "/" + relative;
}

PoseTrajectory line(int n, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  PoseTrajectory t;
  for (int i = 0; i < n; ++i) {
    t.t_s.push_back(0.05 * i);
    kinematics::Pose p = kinematics::poseFromRotationVector(
        from + (to - from) * (static_cast<double>(i) / (n - 1)), Eigen::Vector3d(M_PI, 0, 0));
    t.poses.push_back(p);
  }
  return t;
}

TEST(EmbodimentMap, RotatesAndScalesAboutTheFirstPoseAndPlacesItAtTheOffset) {
  PoseTrajectory demo = line(3, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(3, 2, 3));
  EmbodimentParameters p;
  p.euler_rad = Eigen::Vector3d(0, 0, M_PI / 2);  // yaw 90 deg: x -> y
  p.scale = 0.5;
  p.offset_m = Eigen::Vector3d(0.4, 0.0, 0.2);
  const PoseTrajectory m = applyEmbodimentMap(demo, p);
  EXPECT_TRUE(m.poses[0].translation().isApprox(Eigen::Vector3d(0.4, 0.0, 0.2)));
  // Last point 2 m along x from the first -> 0.5 * 2 m along y.
  EXPECT_LT((m.poses[2].translation() - Eigen::Vector3d(0.4, 1.0, 0.2)).norm(), 1e-12);
  const Eigen::Matrix3d expected =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()) * demo.poses[1].linear();
  EXPECT_TRUE(m.poses[1].linear().isApprox(expected, 1e-12));
}

TEST(EmbodimentMap, MeanFilterKeepsEndsAndAveragesInside) {
  Eigen::MatrixXd x(5, 1);
  x << 0, 3, 0, 3, 9;
  const Eigen::MatrixXd f = meanFilter(x, 3);
  EXPECT_DOUBLE_EQ(f(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(f(1, 0), 1.0);
  EXPECT_DOUBLE_EQ(f(2, 0), 2.0);
  EXPECT_DOUBLE_EQ(f(3, 0), 4.0);
  EXPECT_DOUBLE_EQ(f(4, 0), 9.0);
  EXPECT_THROW((void)meanFilter(x, 2), std::invalid_argument);
}

TEST(CapsuleModel, SegmentDistances) {
  using V = Eigen::Vector3d;
  EXPECT_NEAR(segmentDistance(V(0, 0, 0), V(1, 0, 0), V(0, 1, 0), V(1, 1, 0)), 1.0, 1e-12);
  EXPECT_NEAR(segmentDistance(V(0, 0, 0), V(1, 0, 0), V(0.5, -1, 1), V(0.5, 1, 1)), 1.0, 1e-12);
  EXPECT_NEAR(segmentDistance(V(0, 0, 0), V(1, 0, 0), V(2, 0, 0), V(3, 0, 0)), 1.0, 1e-12);
  EXPECT_NEAR(segmentDistance(V(0, 0, 0), V(0, 0, 0), V(3, 4, 0), V(3, 4, 0)), 5.0, 1e-12);
}

TEST(CapsuleModel, Ur5HomeIsFreeAndAFoldedElbowCollides) {
  const EmbodimentTarget ur5 = loadEmbodimentTarget(sourceFile("config/ur5.yaml"));
  ASSERT_EQ(ur5.capsules.capsules.size(), 6U);
  kinematics::JointVector q(6);
  q << 0, -M_PI / 2, M_PI / 2, -M_PI / 2, -M_PI / 2, 0;
  EXPECT_FALSE(checkSelfCollision(ur5.capsules, ur5.kinematics.chain, q).colliding);
  q << 0, M_PI / 2, 0, -M_PI / 2, -M_PI / 2, 0;  // upper arm pointing down through the base
  const auto c = checkSelfCollision(ur5.capsules, ur5.kinematics.chain, q);
  EXPECT_TRUE(c.colliding);
  EXPECT_LT(c.clearance_m, 0.0);
  EXPECT_EQ(ur5.velocity_max_rad_s.size(), 6);
  EXPECT_NEAR(ur5.velocity_max_rad_s[0], 3.14, 1e-12);
}

TEST(CapsuleModel, BadEntriesNameTheLine) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("bad_caps_" + std::to_string(::getpid()) + ".yaml"))
                               .string();
  std::ofstream(path)
      << "name: x\nkinematics:\n  collision:\n    capsules:\n"
         "      - {name: a, frame: 9, from_m: [0,0,0], to_m: [0,0,1], radius_m: 0.1}\n";
  try {
    (void)loadCapsuleModel(path, 6);
    FAIL() << "frame 9 of a 6-joint chain must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":5: collision: frame"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove(path);
}

TEST(EmbodimentObjective, TermsOfAStraightReachableLine) {
  const EmbodimentTarget ur5 = loadEmbodimentTarget(sourceFile("config/ur5.yaml"));
  const TrajectoryIk ik(ur5, 2);
  const PoseTrajectory m =
      line(11, Eigen::Vector3d(0.4, -0.1, 0.3), Eigen::Vector3d(0.4, 0.1, 0.4));
  Eigen::MatrixXd q;
  std::vector<char> reachable;
  const EmbodimentWeights w;
  const auto t = evaluateEmbodiment(m, ur5, ik, w, q, reachable);
  EXPECT_DOUBLE_EQ(t.reachable_fraction, 1.0);
  EXPECT_NEAR(t.reachability, std::exp(10.0), 1e-6);
  EXPECT_NEAR(t.distance, Eigen::Vector3d(0.4, 0.1, 0.4).norm(), 1e-12);
  EXPECT_NEAR(t.height, 11 * 0.35, 1e-9);
  EXPECT_NEAR(t.size, 0.2 + 0.1, 1e-12);
  int colliding = 0;  // the count is the capsule model's verdict on the solutions
  for (Eigen::Index i = 0; i < q.rows(); ++i) {
    const kinematics::JointVector qi = q.row(i).transpose();
    colliding += checkSelfCollision(ur5.capsules, ur5.kinematics.chain, qi).colliding ? 1 : 0;
  }
  EXPECT_EQ(t.collisions, colliding);
  EXPECT_GT(t.velocity, 0.0);
  EXPECT_NEAR(t.value,
              t.reachability - 100 * t.velocity - 10 * t.acceleration - t.jerk -
                  100 * t.collisions - 0.1 * t.distance + 50 * t.height + 100 * t.size,
              1e-6);
  // Every solution reproduces its pose.
  for (Eigen::Index i = 0; i < q.rows(); ++i) {
    const kinematics::JointVector qi = q.row(i).transpose();
    EXPECT_LT((ur5.kinematics.chain.forward(qi).translation() -
               m.poses[static_cast<std::size_t>(i)].translation())
                  .norm(),
              1e-9);
  }
  // Out of reach: 3 m away.
  const PoseTrajectory far = line(5, Eigen::Vector3d(3, 0, 0), Eigen::Vector3d(3, 0.1, 0));
  const auto tf = evaluateEmbodiment(far, ur5, ik, w, q, reachable);
  EXPECT_DOUBLE_EQ(tf.reachable_fraction, 0.0);
  EXPECT_DOUBLE_EQ(tf.reachability, 1.0);
}

TEST(Mocap, ReadsTheQualisysFileByMarkerName) {
  const auto rec = readMocapTsv(sourceFile("tests/data/pick_and_place_mocap/subject1_run1.tsv"));
  EXPECT_EQ(rec.markers.size(), 13U);
  EXPECT_DOUBLE_EQ(rec.frequency_hz, 60.0);
  EXPECT_EQ(rec.frames.front(), 690);
  const Eigen::Index top = rec.marker("Hand top");
  EXPECT_EQ(top, 2);
  EXPECT_NEAR(rec.xyz_m(0, 3 * top), 0.373477, 1e-12);  // first row, mm -> m
  EXPECT_THROW((void)rec.marker("Nose"), InputError);
  const PoseTrajectory seg = handPoseTrajectory(rec, 690, 797);  // approach_forward
  EXPECT_EQ(seg.size(), 108U);
  EXPECT_DOUBLE_EQ(seg.t_s.front(), 0.0);
  EXPECT_NEAR(seg.t_s.back(), 107.0 / 60.0, 1e-3);
  EXPECT_TRUE(seg.poses[10].linear().isUnitary(1e-9));
}

class EmbodyRealSegment : public ::testing::TestWithParam<const char*> {};

TEST_P(EmbodyRealSegment, ApproachForwardIsTransferred) {
  const auto rec = readMocapTsv(sourceFile("tests/data/pick_and_place_mocap/subject1_run1.tsv"));
  PoseTrajectory seg = handPoseTrajectory(rec, 690, 797);
  const EmbodimentTarget target = loadEmbodimentTarget(sourceFile(GetParam()));
  for (auto& p : seg.poses) {
    p.linear() = kinematics::rotationFromVector(target.tool_rotvec_rad);  // tool down
  }
  EmbodimentOptions o;
  o.cma.seed = 3;
  const EmbodimentResult r = embodyTrajectory(seg, target, o);
  // The path (1 m long, 0.79 m sideways, 0.63 m up in 1.8 s) fits into every
  // workspace; the UR10 follows it within its limits, the UR5 (elbow within
  // 0.2 % of 3.14 rad/s) and the iiwa 7 (A2, A4 up to 1.6 times their limits)
  // only faster than their joints allow, which is said, never clipped.
  if (target.name() == "ur10") {
    EXPECT_TRUE(r.ok()) << (r.failures.empty() ? "" : r.failures.front());
  }
  for (const auto& f : r.failures) {
    EXPECT_EQ(f.rfind("velocity: ", 0), 0U) << f;
  }
  EXPECT_EQ(r.reachable, r.samples);
  EXPECT_EQ(r.colliding, 0);
  EXPECT_LT(r.max_deviation_m, 0.01);
  // The mapped path keeps the demonstration's shape (scale 1, no rotation):
  // its first pose is at b and it is the demonstration shifted.
  const Eigen::Vector3d shift = r.parameters.offset_m - seg.poses.front().translation();
  EXPECT_LT((r.mapped.poses[50].translation() - (seg.poses[50].translation() + shift)).norm(),
            0.01);
  // Same seed, same result.
  const EmbodimentResult again = embodyTrajectory(seg, target, o);
  EXPECT_EQ(again.parameters.offset_m, r.parameters.offset_m);
}

INSTANTIATE_TEST_SUITE_P(Robots, EmbodyRealSegment,
                         ::testing::Values("config/ur5.yaml", "config/ur10.yaml",
                                           "config/iiwa7.yaml"));

/// A robot described by a kinematics section alone (no HAL part): the UR5's
/// DH table solved as a general chain, as a new arm (DFKI COMPI, say) would be
/// added.
std::string writeChainYaml(const std::string& tag, const std::string& embodiment) {
  std::string path = (std::filesystem::temp_directory_path() /
                      ("chain_" + tag + "_" + std::to_string(::getpid()) + ".yaml"))
                         .string();
  std::ofstream(path)
      << "name: yaml_arm\nkinematics:\n  model: chain\n"
         "  base: {xyz_m: [0, 0, 0], rpy_rad: [0, 0, 0]}\n"
         "  tool: {xyz_m: [0, 0, 0], rpy_rad: [0, 0, 0]}\n"
         "  joints:\n"
         "    - {name: j1, d_m: 0.089159, a_m: 0, alpha_rad: 1.5707963267948966, range_rad: [-3.2, "
         "3.2]}\n"
         "    - {name: j2, d_m: 0, a_m: -0.425, alpha_rad: 0.0, range_rad: [-3.2, 3.2]}\n"
         "    - {name: j3, d_m: 0, a_m: -0.39225, alpha_rad: 0.0, range_rad: [-3.2, 3.2]}\n"
         "    - {name: j4, d_m: 0.10915, a_m: 0, alpha_rad: 1.5707963267948966, range_rad: [-3.2, "
         "3.2]}\n"
         "    - {name: j5, d_m: 0.09465, a_m: 0, alpha_rad: -1.5707963267948966, range_rad: [-3.2, "
         "3.2]}\n"
         "    - {name: j6, d_m: 0.0823, a_m: 0, alpha_rad: 0.0, range_rad: [-3.2, 3.2]}\n"
      << embodiment;
  return path;
}

TEST(Embodiment, AnyYamlChainIsATargetAndItsEmbodimentSectionIsRead) {
  const std::string path =
      writeChainYaml("ok",
                     "  embodiment:\n    seed_rad: [0, -1.5707963267948966, 1.5707963267948966, "
                     "-1.5707963267948966, -1.5707963267948966, 0]\n    tool_rotvec_rad: "
                     "[3.141592653589793, 0, 0]\n");
  const EmbodimentTarget t = loadEmbodimentTarget(path);
  std::filesystem::remove(path);
  EXPECT_EQ(t.name(), "yaml_arm");
  ASSERT_EQ(t.seed_rad.size(), 6);
  EXPECT_DOUBLE_EQ(t.seed_rad[1], -1.5707963267948966);
  EXPECT_TRUE(t.tool_rotvec_given);
  EXPECT_EQ(t.velocity_max_rad_s.size(), 0);  // no HAL part: not checked, and said so
  const TrajectoryIk ik(t, 2);
  EXPECT_EQ(ik.defaultSeed(), t.seed_rad);
  // A 20 cm line, tool down, maps with every pose reached by the numerical IK.
  PoseTrajectory demo = line(12, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.2, 0, 0));
  for (auto& p : demo.poses) {
    p.linear() = kinematics::rotationFromVector(t.tool_rotvec_rad);
  }
  const EmbodimentResult r = embodyTrajectory(demo, t);
  EXPECT_TRUE(r.ok()) << (r.failures.empty() ? "" : r.failures.front());
  EXPECT_EQ(r.reachable, r.samples);
  EXPECT_LT(r.max_deviation_m, 0.005);
  bool velocity_unchecked = false;
  for (const auto& u : r.unchecked) {
    velocity_unchecked = velocity_unchecked || u.rfind("velocity", 0) == 0;
  }
  EXPECT_TRUE(velocity_unchecked);
}

TEST(Embodiment, BadEmbodimentAndAccelerationEntriesNameTheLine) {
  const std::pair<const char*, const char*> cases[] = {
      {"  embodiment:\n    seed_rad: [0, 0, 0]\n", ":14: embodiment: seed_rad: expected 6 numbers"},
      {"  embodiment:\n    seed_rad: [0, 0, 4, 0, 0, 0]\n",
       ":14: embodiment: seed_rad: j3 outside"},
      {"  embodiment:\n    tool: [0, 0, 0]\n", ":14: embodiment: unknown field 'tool'"},
      {"  embodiment: [0, 0, 0]\n", ":13: embodiment: expected a map (seed_rad, tool_rotvec_rad)"},
      {"  embodiment:\n    tool_rotvec_rad: [3.14, 0]\n",
       ":14: embodiment: tool_rotvec_rad: expected 3 numbers"},
      {"  embodiment:\n    seed_rad: [0, 0, x, 0, 0, 0]\n",
       ":14: embodiment: seed_rad: expected numbers"},
      {"  acceleration_max_rad_s2: [10, 10]\n",
       ":13: acceleration_max_rad_s2: expected one value per joint"},
      {"  acceleration_max_rad_s2: [10, 10, 10, 10, ten, 10]\n",
       ":13: acceleration_max_rad_s2: expected numbers"},
  };
  int k = 0;
  for (const auto& [text, expected] : cases) {
    const std::string path = writeChainYaml("bad" + std::to_string(k++), text);
    try {
      (void)loadEmbodimentTarget(path);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path + expected), std::string::npos) << e.what();
    }
    std::filesystem::remove(path);
  }
  try {
    (void)loadEmbodimentTarget(sourceFile("config/gifu_hand.yaml"));
    ADD_FAILURE() << "the hand was taken as a target";
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find(
            "gifu_hand.yaml: kinematics: a hand is not an embodiment target (arm chains only)"),
        std::string::npos)
        << e.what();
  }
}

TEST(Embodiment, ReportsLimitViolationsInsteadOfClipping) {
  // A 0.6 m jump in 50 ms cannot be followed by the UR5 within 3.14 rad/s.
  const EmbodimentTarget ur5 = loadEmbodimentTarget(sourceFile("config/ur5.yaml"));
  PoseTrajectory demo = line(8, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0.05, 0));
  for (std::size_t i = 4; i < demo.size(); ++i) {
    demo.poses[i].translation().x() += 0.6;
  }
  EmbodimentOptions o;
  o.smoothing_window = 1;
  const EmbodimentResult r = embodyTrajectory(demo, ur5, o);
  ASSERT_FALSE(r.ok());
  bool velocity = false;
  for (const auto& f : r.failures) {
    velocity = velocity || f.rfind("velocity: ", 0) == 0;
  }
  EXPECT_TRUE(velocity) << r.failures.front();
  EXPECT_GT(r.max_velocity_rad_s.maxCoeff(), 3.14);
}

}  // namespace
}  // namespace skillsynth::host::learn
