// The placed start (ball_placement.hpp): the hand in the tape's first
// posture, the balls set down in it clear of every finger and of each other,
// held by damping, at rest when the tape starts; and the tape still swaps.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "skillsynth/hal/mujoco/mujoco_hardware.hpp"
#include "skillsynth/hal/mujoco/mujoco_scene.hpp"
#include "skillsynth/host/physics/ball_placement.hpp"
#include "skillsynth/host/physics/bench_run.hpp"
#include "skillsynth/host/physics/suite_search.hpp"
#include "skillsynth/host/physics/swap_detector.hpp"
#include "skillsynth/host/physics/swap_suite.hpp"
#include "skillsynth/host/recording.hpp"
#include "test_dirs.hpp"

namespace {

namespace physics = skillsynth::host::physics;
namespace mujoco = skillsynth::hal::mujoco;

const std::string kSource = skillsynth::test::sourceDir();
const std::string kRobot = kSource + "/config/gifu_hand.yaml";
// The tape the start protocol was made for: its first posture curls index
// and middle over the palm's far end.
const std::string kTape = kSource + "/config/tapes/swap_fast.csv";

struct Fixture {
  physics::BenchModel model = physics::loadBenchModel(kRobot);
  physics::ActuatorTape tape = physics::prepareForBench(
      skillsynth::host::readRecording(kTape), kTape, physics::preparedCondition(2.5), model.robot);
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

double distance(const mujoco::Vec3& u, const mujoco::Vec3& v) {
  return std::hypot(u[0] - v[0], u[1] - v[1], u[2] - v[2]);
}

std::array<mujoco::Vec3, 2> starts(const physics::BenchModel& model, const mujoco::MujocoScene& s) {
  std::array<mujoco::Vec3, 2> out{};
  for (std::size_t k = 0; k < 2; ++k) {
    for (std::size_t c = 0; c < 3; ++c) {
      out[k][c] = model.physics.ball_start_m[k][c];
    }
  }
  physics::separateBallStarts(out, s.ballRadiusM(0), s.ballRadiusM(1));
  return out;
}

TEST(StartProtocol, NamesParse) {
  EXPECT_EQ(physics::parseStartProtocol("rest"), physics::StartProtocol::kRest);
  EXPECT_EQ(physics::parseStartProtocol("placed"), physics::StartProtocol::kPlaced);
  EXPECT_STREQ(physics::toString(physics::StartProtocol::kPlaced), "placed");
  EXPECT_THROW((void)physics::parseStartProtocol("dropped"), std::invalid_argument);
}

TEST(StartProtocol, PlacedBallsClearTheFirstPostureForEveryBallKind) {
  const Fixture& f = fixture();
  for (const std::string& kind : f.model.ball_kinds) {
    for (const double radius_scale : {1.0, 1.08}) {
      SCOPED_TRACE(kind + " radius x" + std::to_string(radius_scale));
      mujoco::MujocoScene scene = mujoco::MujocoScene::fromXml(f.model.mjcfOf(kind), kind);
      mujoco::ScenePerturbation p;
      p.ball_radius_scale = radius_scale;
      scene.perturb(p);
      mujoco::MujocoOptions options;
      options.initial_position_rad = f.tape.samples.front();
      options.ball_start_palm_m = starts(f.model, scene);
      mujoco::MujocoHardware hardware(f.model.robot, scene, options);
      const physics::BallPlacement placed =
          physics::placeBallsClear(scene, options.ball_start_palm_m);
      for (int k = 0; k < 2; ++k) {
        // Clear of the palm, every finger, the thumb and the other ball, by
        // the description's 0.5 mm, checked again from scratch.
        EXPECT_GE(placed.clearance_m[k], physics::kPlacedClearanceM - 1e-6);
        EXPECT_GE(scene.ballClearanceM(k, 0.005), physics::kPlacedClearanceM - 1e-6);
        EXPECT_LT(distance(scene.ballInPalm(k), placed.centre_palm_m[k]), 1e-9);
        EXPECT_LE(placed.raised_m[k], physics::kMaxPlacementRaiseM);
      }
      EXPECT_GE(distance(scene.ballInPalm(0), scene.ballInPalm(1)),
                scene.ballRadiusM(0) + scene.ballRadiusM(1) + physics::kPlacedClearanceM - 1e-6);
      EXPECT_LT(scene.maxPenetrationM(), 1e-9);  // no contact pressed in
      // The hand is where the tape starts.
      for (std::size_t i = 0; i < f.model.robot.actuators.size(); ++i) {
        EXPECT_NEAR(hardware.truePositionRad(i), f.tape.samples.front()[i], 1e-12);
      }
    }
  }
}

TEST(StartProtocol, ClearanceSeesOverlapAndPlacingRaisesABallOffAFinger) {
  const Fixture& f = fixture();
  mujoco::MujocoScene scene = mujoco::MujocoScene::fromXml(f.model.mjcfOf(""), "wooden");
  // Fingers straight but the index lifted 0.3 rad: its proximal link rises
  // from the palm's far edge (palm y 40 mm) over where a ball would lie.
  mujoco::MujocoOptions options;
  for (std::size_t i = 0; i < f.model.robot.actuators.size(); ++i) {
    if (f.model.robot.actuators[i].name == "index_prox") {
      options.initial_position_rad[i] = 0.3;
    }
  }
  mujoco::MujocoHardware hardware(f.model.robot, scene, options);
  // Half sunk into the palm: the clearance is minus half the radius.
  scene.placeBall(1, mujoco::Vec3{-0.03, -0.03, 0.5});
  scene.placeBall(0, mujoco::Vec3{0.0, 0.0, 0.5 * scene.ballRadiusM(0)});
  EXPECT_NEAR(scene.ballClearanceM(0, 0.005), -0.5 * scene.ballRadiusM(0), 2e-4);
  // Far from everything: the probe.
  scene.placeBall(0, mujoco::Vec3{0.0, 0.0, 0.3});
  EXPECT_DOUBLE_EQ(scene.ballClearanceM(0, 0.005), 0.005);
  // A start over the lifted index finger: raised until clear of it.
  const std::array<mujoco::Vec3, 2> over{mujoco::Vec3{0.03, 0.07, 0.0005},
                                         mujoco::Vec3{-0.02, -0.02, 0.0005}};
  const physics::BallPlacement placed = physics::placeBallsClear(scene, over);
  EXPECT_GT(placed.raised_m[0], 0.0);
  EXPECT_DOUBLE_EQ(placed.raised_m[1], 0.0);
  EXPECT_GE(placed.clearance_m[0], physics::kPlacedClearanceM - 1e-6);
  EXPECT_LT(placed.clearance_m[0], physics::kPlacedClearanceM + 0.0011);  // the lowest 1 mm step
}

TEST(StartProtocol, HeldBallsSinkAtTheDampedSpeedAndAreFreeAfter) {
  const Fixture& f = fixture();
  mujoco::MujocoScene scene = mujoco::MujocoScene::fromXml(f.model.mjcfOf(""), "wooden");
  mujoco::MujocoOptions options;
  mujoco::MujocoHardware hardware(f.model.robot, scene, options);
  scene.placeBall(0, mujoco::Vec3{0.0, 0.0, 0.1});
  scene.placeBall(1, mujoco::Vec3{0.0, -0.04, 0.2});
  const double tau = 0.03;
  scene.holdBalls(tau);
  for (int i = 0; i < 200; ++i) {  // 0.2 s, nearly 7 time constants
    ASSERT_TRUE(scene.step());
  }
  // Terminal speed g tau = 0.29 m/s (free fall would be 2 m/s by now).
  EXPECT_NEAR(scene.ballSpeedMps(0), 9.81 * tau, 0.01);
  scene.holdBalls(0.0);
  EXPECT_EQ(
      scene.model()->dof_damping[scene.model()->jnt_dofadr[scene.model()->body_jntadr[mj_name2id(
          scene.model(), mjOBJ_BODY, "ball_a")]]],
      0.0);
  const double v0 = scene.ballSpeedMps(1);
  for (int i = 0; i < 50; ++i) {
    ASSERT_TRUE(scene.step());
  }
  EXPECT_NEAR(scene.ballSpeedMps(1) - v0, 9.81 * 0.05, 0.01);  // falling freely again
}

physics::RunResult placedRun(const std::string& kind, double seconds,
                             physics::StartProtocol start = physics::StartProtocol::kPlaced) {
  const Fixture& f = fixture();
  physics::RunConditions c;
  c.ball_kind = kind;
  physics::RunOptions options;
  options.seconds = seconds;
  options.start = start;
  return physics::runBench(f.model, f.tape, c, options);
}

TEST(StartProtocol, PlacedBallsAreAtRestWhenTheTapeStartsAndTheTapeSwaps) {
  const physics::RunResult r = placedRun("", 12.0);
  ASSERT_FALSE(r.diverged);
  EXPECT_EQ(r.fault, "none");
  EXPECT_EQ(r.start, physics::StartProtocol::kPlaced);
  // At the description's starts (+-16 mm) the ball on the little side rolls
  // off over the nearly straight little finger; the tries 0, +2, -2, +4, -4
  // and +6 mm find both lying still with the pair 6 mm towards the index.
  EXPECT_TRUE(r.placement.resting);
  EXPECT_EQ(r.placement.tries, 6);
  EXPECT_NEAR(r.placement.shift_x_m, 0.006, 1e-12);
  EXPECT_DOUBLE_EQ(r.placement.raised_m[0], 0.0);  // the first posture leaves the palm free
  EXPECT_DOUBLE_EQ(r.placement.raised_m[1], 0.0);
  // At rest (measured: a few um/s), on the palm against the curled fingers.
  EXPECT_LT(r.start_speed_mps[0], 1e-4);
  EXPECT_LT(r.start_speed_mps[1], 1e-4);
  const auto at_start = std::find_if(r.trace.begin(), r.trace.end(),
                                     [](const physics::BallSample& b) { return b.t_s >= 0.0; });
  ASSERT_NE(at_start, r.trace.end());
  for (const mujoco::Vec3& p : {at_start->a, at_start->b}) {
    EXPECT_NEAR(p[2], 0.0125, 1e-3);
    EXPECT_GT(p[1], 0.025);
  }
  EXPECT_GT(distance(at_start->a, at_start->b), 0.025 - 1e-4);
  const physics::SwapCount c = physics::countSwaps(r.trace, 0.0);
  EXPECT_FALSE(c.dropped);
  EXPECT_GE(c.swaps, 3);  // one per 3 s period, the first counted at 4.1 s
  EXPECT_LT(r.max_penetration_m, 2e-3);
}

// A start with no room for a ball at any try (here on the thumb, a post
// standing up from the palm higher than the 80 mm a ball is raised, within
// 16 mm of every shift; in session 9 a searched candidate's curled fingers
// did it over the palm and ended the search): the run fails with a fault
// instead of throwing, and a validation counts it as not clean.
TEST(StartProtocol, NoRoomForABallIsAFailedRunNotAnError) {
  const Fixture& f = fixture();
  mujoco::MujocoScene scene = mujoco::MujocoScene::fromXml(f.model.mjcfOf(""), "wooden");
  mujoco::MujocoHardware hardware(f.model.robot, scene, mujoco::MujocoOptions{});
  // The thumb's base: hand (0.030, 0.035), the palm's centre at hand
  // (0.055, -0.002), so palm (0.037, -0.025).
  const mujoco::Vec3 on_thumb{0.037, -0.025, 0.0005};
  const std::array<mujoco::Vec3, 2> buried{on_thumb, mujoco::Vec3{-0.03, 0.03, 0.0005}};
  EXPECT_THROW((void)physics::placeBallsClear(scene, buried), physics::NoPlacement);
  physics::RunConditions c;
  c.ball_start_offset_m[0] = mujoco::Vec3{on_thumb[0] - f.model.physics.ball_start_m[0][0],
                                          on_thumb[1] - f.model.physics.ball_start_m[0][1], 0.0};
  physics::RunOptions options;
  options.seconds = 2.0;
  const physics::RunResult r = physics::runBench(f.model, f.tape, c, options);
  EXPECT_EQ(r.fault, physics::kNoPlacementFault);
  EXPECT_EQ(r.start, physics::StartProtocol::kPlaced);
  EXPECT_FALSE(r.placement.resting);
  EXPECT_EQ(r.placement.tries, 17);  // 0, then +-2 .. +-16 mm
  EXPECT_TRUE(r.trace.empty());
  const physics::SuiteValidation v = physics::validateOnSuite(
      f.model, f.tape, {physics::Perturbation{"buried", c}}, 1, 2.0, nullptr, options);
  EXPECT_EQ(v.runs, 2);
  EXPECT_LE(v.clean_runs, 1);  // the nominal at most
  // The rest start puts the balls where the description says, no tries.
  options.start = physics::StartProtocol::kRest;
  c.ball_start_offset_m[0] = mujoco::Vec3{};
  EXPECT_EQ(physics::runBench(f.model, f.tape, c, options).fault, "none");
}

TEST(StartProtocol, PlacedStyrofoamIsStillInTheHandWhenTheTapeStarts) {
  // With the rest start these balls are flung out over the index edge while
  // the hand moves to the first posture (a drop at t = 0, every seed).
  const physics::RunResult rest = placedRun("styrofoam", 0.5, physics::StartProtocol::kRest);
  const physics::SwapCount cr = physics::countSwaps(rest.trace, 0.0);
  const physics::RunResult r = placedRun("styrofoam", 0.5);
  const physics::SwapCount c = physics::countSwaps(r.trace, 0.0);
  EXPECT_TRUE(cr.dropped);
  EXPECT_FALSE(c.dropped);
  EXPECT_LT(r.start_speed_mps[0], 0.005);
  EXPECT_LT(r.start_speed_mps[1], 0.005);
}

// Target A (docs/physics.md, session 10): swap_placed.csv drops the large
// metal pair in its first cycle in every seed (seed 1: below at 3.35 s);
// swap_placed_a.csv, the same parameters with the index curled 6.9 deg less
// at keyframe 0 and the ring's abduction 3.4 deg smaller at keyframe 3,
// keeps them and swaps once per 3 s period.
TEST(StartProtocol, TargetATapeKeepsTheLargeMetalPairSwapPlacedDrops) {
  const physics::BenchModel& model = fixture().model;
  const std::vector<physics::Perturbation> suite = physics::perturbationSuite(14);
  const auto large = std::find_if(suite.begin(), suite.end(), [](const physics::Perturbation& p) {
    return p.name == "ball_large_metal";
  });
  ASSERT_NE(large, suite.end());
  const physics::RunConditions conditions = physics::seededConditions(*large, 1);
  physics::RunOptions options;
  options.seconds = 12.0;
  ASSERT_EQ(options.start, physics::StartProtocol::kPlaced);
  const auto play = [&](const std::string& name) {
    const std::string path = kSource + "/config/tapes/" + name;
    const physics::ActuatorTape tape = physics::prepareForBench(
        skillsynth::host::readRecording(path), path, physics::preparedCondition(2.5), model.robot);
    return physics::countSwaps(physics::runBench(model, tape, conditions, options).trace, 0.0);
  };
  const physics::SwapCount before = play("swap_placed.csv");
  EXPECT_TRUE(before.dropped);
  EXPECT_NEAR(before.drop_t_s, 3.35, 0.15);
  EXPECT_EQ(before.swaps, 0);
  const physics::SwapCount after = play("swap_placed_a.csv");
  EXPECT_FALSE(after.dropped);
  EXPECT_GE(after.swaps, 3);  // the first counted at about 4.1 s
  EXPECT_NEAR(after.mean_period_s, 3.0, 0.1);
}

/// A shipped tape at alpha 2.5 (placed start) on the suite's large metal
/// pair, 6 s a run: the pair target A's tapes lose, if at all, in the first
/// cycle.
struct LargeMetalAtSpeed {
  physics::Perturbation large;
  physics::ActuatorTape tape;
  physics::RunOptions options;

  [[nodiscard]] physics::ConditionScore score(int seeds, int first_seed) const {
    return physics::scoreCondition(fixture().model, tape, "speedup_2.5", {large}, seeds, options,
                                   false, first_seed);
  }
};

LargeMetalAtSpeed largeMetalAtSpeed(const std::string& tape_name) {
  const std::vector<physics::Perturbation> suite = physics::perturbationSuite(14);
  const auto large = std::find_if(suite.begin(), suite.end(), [](const physics::Perturbation& p) {
    return p.name == "ball_large_metal";
  });
  if (large == suite.end()) {
    throw std::logic_error("the suite has no ball_large_metal");
  }
  const std::string path = kSource + "/config/tapes/" + tape_name;
  LargeMetalAtSpeed out{
      *large,
      physics::prepareForBench(skillsynth::host::readRecording(path), path,
                               physics::preparedCondition(2.5), fixture().model.robot),
      {}};
  out.options.seconds = 6.0;
  return out;
}

// The runs of one perturbation are seeds first_seed.. of it (seeds a tape
// was not chosen on can be held out), judged against the nominal's seed 1:
// swap_placed_a.csv keeps the large metal pair in seed 9 and drops it in
// seed 10, over the little finger at 3.28 s before its first swap (session
// 11; the one drop of that pair in seeds 1-10).
TEST(StartProtocol, ScoreConditionRunsTheSeedsFromTheFirstSeed) {
  const LargeMetalAtSpeed bench = largeMetalAtSpeed("swap_placed_a.csv");
  const physics::ConditionScore score = bench.score(2, 9);
  ASSERT_EQ(score.runs.size(), 2U);
  EXPECT_EQ(score.runs[0].seed, 9U);
  EXPECT_EQ(score.runs[1].seed, 10U);
  EXPECT_EQ(score.reference_swaps, 1);  // the nominal, seed 1: its first swap at 3.9 s
  EXPECT_FALSE(score.runs[0].count.dropped);
  EXPECT_EQ(score.runs[0].count.swaps, 1);
  const physics::SwapCount& dropped = score.runs[1].count;
  EXPECT_TRUE(dropped.dropped);
  EXPECT_NEAR(dropped.drop_t_s, 3.28, 0.05);
  EXPECT_EQ(dropped.swaps, 0);
  EXPECT_STREQ(physics::dropSide(dropped.drop_position_m), "little");
  EXPECT_EQ(score.clean_runs, 1);
  EXPECT_THROW((void)bench.score(1, 0), std::invalid_argument);
}

// Target A's margin (session 11): swap_placed_a2.csv, keyframe 0's ring
// abduction 2.9 deg further than swap_placed_a.csv's, keeps the large metal
// pair of seed 10 (swap_placed_a.csv: dropped at 3.28 s, above) and swaps
// it as in seed 9.
TEST(StartProtocol, TargetAMarginTapeKeepsTheLargeMetalPairOfSeedTen) {
  const physics::ConditionScore score = largeMetalAtSpeed("swap_placed_a2.csv").score(2, 9);
  ASSERT_EQ(score.runs.size(), 2U);
  for (const physics::RunScore& r : score.runs) {
    EXPECT_FALSE(r.count.dropped) << "seed " << r.seed;
    EXPECT_EQ(r.count.swaps, 1) << "seed " << r.seed;  // the first at 3.9 s
  }
  EXPECT_EQ(score.clean_runs, 2);
}

}  // namespace
