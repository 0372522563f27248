// The generated physics model: one source (the robot description), the
// structure the issue asks for, and the model's sanity (balls at rest in the
// held hand do not drift, contacts do not sink in).

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "skillsynth/hal/mujoco/mujoco_scene.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/kinematics/kinematics_config.hpp"
#include "skillsynth/host/physics/bench_run.hpp"
#include "skillsynth/host/physics/hand_mjcf.hpp"
#include "skillsynth/host/physics/physics_config.hpp"
#include "skillsynth/host/physics/swap_detector.hpp"
#include "test_dirs.hpp"

namespace {

namespace physics = skillsynth::host::physics;
namespace mujoco = skillsynth::hal::mujoco;

const std::string kRobot = std::string(skillsynth::test::sourceDir()) + "/config/gifu_hand.yaml";

std::string generated(const std::string& balls = {}) {
  const auto robot = skillsynth::hal::loadRobotConfig(kRobot);
  const auto kin = skillsynth::host::kinematics::loadRobotKinematics(kRobot);
  const auto phys = physics::loadPhysicsConfig(kRobot);
  return physics::generateHandMjcf(robot, kin, phys, balls);
}

TEST(PhysicsModel, CommittedModelIsTheGeneratorsOutput) {
  // config/gifu_hand_mujoco.xml (what skillsynth-rt --hal mujoco loads) must
  // not drift from the description it is generated from.
  std::ifstream in(std::string(skillsynth::test::sourceDir()) + "/config/gifu_hand_mujoco.xml");
  std::stringstream s;
  s << in.rdbuf();
  // The generator names its source file in the header comment; compare the rest.
  const std::string committed = s.str();
  const std::string fresh = generated();
  ASSERT_FALSE(committed.empty());
  EXPECT_EQ(committed.substr(committed.find('\n')), fresh.substr(fresh.find('\n')))
      << "regenerate: skillsynth physics-model -o config/gifu_hand_mujoco.xml";
}

TEST(PhysicsModel, SixteenActuatedJointsFourCoupledTwoBalls) {
  mujoco::MujocoScene scene = mujoco::MujocoScene::fromXml(generated(), "gifu");
  const mjModel* m = scene.model();
  const auto robot = skillsynth::hal::loadRobotConfig(kRobot);
  int hinges = 0;
  for (int j = 0; j < m->njnt; ++j) {
    hinges += m->jnt_type[j] == mjJNT_HINGE ? 1 : 0;
  }
  EXPECT_EQ(hinges, 20);  // 16 actuated + 4 coupled distal joints
  EXPECT_EQ(m->neq, 4);
  for (int e = 0; e < m->neq; ++e) {
    EXPECT_EQ(m->eq_type[e], mjEQ_JOINT);
    EXPECT_DOUBLE_EQ(m->eq_data[static_cast<std::ptrdiff_t>(mjNEQDATA) * e + 1],
                     1.0);  // ratio 1 (couplings:)
  }
  for (const auto& a : robot.actuators) {
    const std::ptrdiff_t id = mj_name2id(m, mjOBJ_JOINT, a.name.c_str());
    ASSERT_GE(id, 0) << a.name;
    EXPECT_DOUBLE_EQ(m->jnt_range[2 * id], a.limits.position_min_rad) << a.name;
    EXPECT_DOUBLE_EQ(m->jnt_range[2 * id + 1], a.limits.position_max_rad) << a.name;
  }
  // Armature from the trial: proximal / middle / distal.
  EXPECT_DOUBLE_EQ(m->dof_armature[scene.dofAddress("index_prox")], 1e-3);
  EXPECT_DOUBLE_EQ(m->dof_armature[scene.dofAddress("index_mid")], 7e-4);
  EXPECT_DOUBLE_EQ(m->dof_armature[scene.dofAddress("index_dist")], 3e-4);
  EXPECT_NEAR(scene.ballRadiusM(0), 0.0125, 1e-12);
  EXPECT_NEAR(scene.ballRadiusM(1), 0.0125, 1e-12);
}

TEST(PhysicsModel, TheThumbsLinksAreContactGeomsTheBallsCannotPass) {
  // The thumb holds still in the swap, but the balls must meet it as a wall
  // (before, its geoms had no contacts and a ball rolled through it).
  mujoco::MujocoScene scene = mujoco::MujocoScene::fromXml(generated(), "gifu");
  const mjModel* m = scene.model();
  const int ball = mj_name2id(m, mjOBJ_BODY, "ball_a");
  ASSERT_GE(ball, 0);
  const int ball_geom = m->body_geomadr[ball];
  int thumb_geoms = 0;
  double capsule_length = 0.0;
  for (int g = 0; g < m->ngeom; ++g) {
    const std::string body = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]);
    if (body.rfind("thumb_", 0) != 0) {
      continue;
    }
    ++thumb_geoms;
    const bool collides = (m->geom_contype[g] & m->geom_conaffinity[ball_geom]) != 0 ||
                          (m->geom_contype[ball_geom] & m->geom_conaffinity[g]) != 0;
    EXPECT_TRUE(collides) << body;
    if (m->geom_type[g] == mjGEOM_CAPSULE) {
      capsule_length += 2.0 * m->geom_size[3 * g + 1];
      EXPECT_NEAR(m->geom_size[3 * g], 0.008, 1e-12) << body;  // physics.finger_radius_m
    }
  }
  EXPECT_EQ(thumb_geoms, 4);
  EXPECT_NEAR(capsule_length, 0.045 + 0.030 + 0.025, 1e-9);  // kinematics.thumb a_m
}

TEST(PhysicsModel, BallKindsComeFromTheConfig) {
  mujoco::MujocoScene scene = mujoco::MujocoScene::fromXml(generated("large_metal"), "gifu");
  EXPECT_NEAR(scene.ballRadiusM(0), 0.015, 1e-12);
  EXPECT_THROW((void)generated("glass"), std::out_of_range);
}

TEST(PhysicsModel, DistalJointFollowsMiddleJoint) {
  mujoco::MujocoScene scene = mujoco::MujocoScene::fromXml(generated(), "gifu");
  scene.reset({mujoco::Vec3{0.016, 0.0, 0.0005}, mujoco::Vec3{-0.016, 0.0, 0.0005}});
  mjData* d = scene.data();
  const int mid = scene.dofAddress("middle_mid");
  for (int i = 0; i < 500; ++i) {
    d->qfrc_applied[mid] = 0.05;  // push the middle joint only
    ASSERT_TRUE(scene.step());
  }
  const double q_mid = d->qpos[scene.qposAddress("middle_mid")];
  const double q_dist = d->qpos[scene.qposAddress("middle_dist")];
  EXPECT_GT(q_mid, 0.3);
  EXPECT_NEAR(q_dist, q_mid, 0.01);
}

TEST(PhysicsModel, PalmFrameBallsStartOnThePalm) {
  mujoco::MujocoScene scene = mujoco::MujocoScene::fromXml(generated(), "gifu");
  scene.reset({mujoco::Vec3{0.016, 0.01, 0.0}, mujoco::Vec3{-0.016, -0.01, 0.0}});
  const mujoco::Vec3 a = scene.ballInPalm(0);
  EXPECT_NEAR(a[0], 0.016, 1e-9);
  EXPECT_NEAR(a[1], 0.01, 1e-9);
  EXPECT_NEAR(a[2], 0.0125, 1e-9);  // resting on the palm surface
}

TEST(PhysicsModel, BadConfigNamesFileAndLine) {
  const std::string path = ::testing::TempDir() + "/bad_physics.yaml";
  std::ofstream(path) << "name: x\nphysics:\n  timestep_s: 0.001\n  hand_tilt_deg: 15\n";
  try {
    (void)physics::loadPhysicsConfig(path);
    FAIL() << "expected an InputError";
  } catch (const skillsynth::host::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_physics.yaml:4: physics.hand_tilt_deg: unknown key"),
              std::string::npos)
        << e.what();
  }
}

// Model sanity (issue 16): the RT controller holds the rest posture; the
// balls roll against the fingers and must then stay put.
TEST(PhysicsModel, BallsAtRestInTheHeldHandDoNotDrift) {
  const physics::BenchModel model = physics::loadBenchModel(kRobot);
  physics::ActuatorTape hold;
  hold.rate_hz = 30.0;
  skillsynth::hal::JointVector q{};
  for (std::size_t i = 0; i < model.robot.actuators.size(); ++i) {
    const std::string& n = model.robot.actuators[i].name;
    q[i] = (n.ends_with("_prox") || n.ends_with("_mid")) && !n.starts_with("thumb") ? 0.6 : 0.0;
  }
  hold.samples.assign(30, q);
  physics::RunOptions options;
  options.settle_s = 3.0;  // the balls roll from the palm centre to the fingers
  options.seconds = 10.0;
  const physics::RunResult r = physics::runBench(model, hold, physics::RunConditions{}, options);
  ASSERT_FALSE(r.diverged);
  ASSERT_EQ(r.fault, "none");
  ASSERT_FALSE(r.trace.empty());
  const physics::BallSample* first = nullptr;
  for (const auto& s : r.trace) {
    if (s.t_s >= 0.0 && first == nullptr) {
      first = &s;
    }
  }
  ASSERT_NE(first, nullptr);
  const physics::BallSample& last = r.trace.back();
  EXPECT_GT(last.t_s, 9.9);
  const auto dist = [](const mujoco::Vec3& u, const mujoco::Vec3& v) {
    return std::hypot(u[0] - v[0], u[1] - v[1], u[2] - v[2]);
  };
  EXPECT_LT(dist(first->a, last.a), 1e-3);
  EXPECT_LT(dist(first->b, last.b), 1e-3);
  // They rest in the hand: on the palm, towards the fingers, apart.
  EXPECT_NEAR(last.a[2], 0.0125, 1e-3);
  EXPECT_GT(last.a[1], 0.01);
  EXPECT_LT(r.max_penetration_m, 2e-3);
}

TEST(PhysicsModel, BallStartsOverlappingAreMovedApartAlongTheirLine) {
  // The description's starts, +-16 mm: the wooden balls (12.5 mm) fit, the
  // Styrofoam ones (17.5 mm) would start 3 mm inside each other.
  std::array<mujoco::Vec3, 2> wooden{mujoco::Vec3{0.016, 0.0, 0.0005},
                                     mujoco::Vec3{-0.016, 0.0, 0.0005}};
  physics::separateBallStarts(wooden, 0.0125, 0.0125);
  EXPECT_DOUBLE_EQ(wooden[0][0], 0.016);
  EXPECT_DOUBLE_EQ(wooden[1][0], -0.016);
  std::array<mujoco::Vec3, 2> styrofoam{mujoco::Vec3{0.016, 0.002, 0.0005},
                                        mujoco::Vec3{-0.016, 0.002, 0.0005}};
  physics::separateBallStarts(styrofoam, 0.0175, 0.0175);
  EXPECT_NEAR(styrofoam[0][0], 0.018, 1e-12);  // 35 mm + the 1 mm gap, about the same centre
  EXPECT_NEAR(styrofoam[1][0], -0.018, 1e-12);
  EXPECT_DOUBLE_EQ(styrofoam[0][1], 0.002);  // along the line: y and z kept
  EXPECT_DOUBLE_EQ(styrofoam[0][2], 0.0005);
  std::array<mujoco::Vec3, 2> same{mujoco::Vec3{0.0, 0.01, 0.0}, mujoco::Vec3{0.0, 0.01, 0.0}};
  physics::separateBallStarts(same, 0.01, 0.0125);
  EXPECT_NEAR(same[1][0] - same[0][0], 0.0235, 1e-12);
  EXPECT_DOUBLE_EQ(same[0][1], 0.01);
}

TEST(PhysicsModel, ABallLostWhileSettlingIsADropWhenTheTapeStarts) {
  // A ball that leaves the hand before the tape begins (placed off the palm
  // here; the light Styrofoam balls are flung out while the hand moves to the
  // tape's first posture) is a drop at t = 0, where the detector counts from.
  // Until session 7 the run stopped while settling, left the detector no
  // sample, and read as "no drop, no swap".
  const physics::BenchModel model = physics::loadBenchModel(kRobot);
  physics::ActuatorTape hold;
  hold.rate_hz = 30.0;
  hold.samples.assign(30, skillsynth::hal::JointVector{});
  physics::RunConditions off_the_palm;
  off_the_palm.ball_start_offset_m[0] = mujoco::Vec3{0.2, 0.0, 0.0};
  physics::RunOptions options;
  options.seconds = 2.0;
  const physics::RunResult r = physics::runBench(model, hold, off_the_palm, options);
  ASSERT_FALSE(r.trace.empty());
  EXPECT_GE(r.trace.back().t_s, 0.0);
  const physics::SwapCount c = physics::countSwaps(r.trace, 0.0);
  EXPECT_TRUE(c.dropped);
  EXPECT_NEAR(c.drop_t_s, 0.0, 0.011);
  EXPECT_EQ(c.dropped_ball, 0);
  EXPECT_TRUE(r.stopped_early);  // half a second after the tape's start
}

}  // namespace
