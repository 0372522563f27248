// swap-improve --no-kicks (session 12): every candidate prepared as
// swap-bench's speedup_A_no_kicks condition plays it, the tape's own kicks
// frozen in its keyframes whatever the search draws there, and the tapes it
// writes saying so, so that swap-bench replays what was judged.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "skillsynth/host/physics/bench_run.hpp"
#include "skillsynth/host/physics/improved_preparation.hpp"
#include "skillsynth/host/physics/keyframe_tape.hpp"
#include "skillsynth/host/physics/swap_detector.hpp"
#include "skillsynth/host/physics/swap_improve.hpp"
#include "skillsynth/host/physics/swap_suite.hpp"
#include "skillsynth/host/recording.hpp"
#include "skillsynth/host/traj/prepare.hpp"
#include "test_dirs.hpp"

namespace {

namespace physics = skillsynth::host::physics;
namespace traj = skillsynth::host::traj;

const std::string kSource = skillsynth::test::sourceDir();
const std::string kRobot = kSource + "/config/gifu_hand.yaml";
const std::string kTapes = kSource + "/config/tapes/";

// swap_placed_faster.csv with its swap-improve line's preparation (alpha
// 7.262): its middle (-5.2 deg) and little (6.9 deg) kicks are above
// prepare's 4.5 deg threshold, so with and without kicks differ.
struct FastTape {
  skillsynth::host::Recording rec;
  Eigen::VectorXd keyframes;
  Eigen::VectorXd x;
};

FastTape fastTape() {
  FastTape t;
  const std::string path = kTapes + "swap_placed_faster.csv";
  t.rec = skillsynth::host::readRecording(path);
  t.keyframes = physics::keyframeParams(t.rec, path);
  const auto p = physics::improvedPreparation(t.rec, path);
  if (!p) {
    ADD_FAILURE() << path << " has no swap-improve line";
    return t;
  }
  t.x = physics::improveStart(t.keyframes, p->speedup, true);
  t.x[physics::ImproveLayout::kSigma2] = p->sigma2_s2;
  t.x[physics::ImproveLayout::kKernels] = p->kernels_per_s;
  t.x[physics::ImproveLayout::kLoopBlend] = p->loop_blend_s;
  return t;
}

void expectSameSamples(const physics::ActuatorTape& a, const physics::ActuatorTape& b) {
  ASSERT_FALSE(a.samples.empty());
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    ASSERT_EQ(a.samples[i], b.samples[i]) << "sample " << i;
  }
}

// A shipped improved tape, prepared for the bench as its swap-improve line
// says (what swap-bench --improved plays).
struct ShippedTape {
  traj::PrepareOptions prepare;
  physics::ActuatorTape tape;
};

ShippedTape shippedTape(const physics::BenchModel& model, const std::string& file) {
  const std::string path = kTapes + file;
  const skillsynth::host::Recording rec = skillsynth::host::readRecording(path);
  const auto p = physics::improvedPreparation(rec, path);
  if (!p) {
    ADD_FAILURE() << path << " has no swap-improve line";
    return {};
  }
  return {*p,
          physics::prepareForBench(rec, path, physics::TapeCondition{"improved", *p}, model.robot)};
}

// The nominal condition's seed-1 run from the placed start.
physics::RunResult nominalPlacedRun(const physics::BenchModel& model,
                                    const physics::ActuatorTape& tape, double seconds) {
  physics::RunOptions run;
  run.seconds = seconds;
  run.start = physics::StartProtocol::kPlaced;
  return physics::runBench(model, tape,
                           physics::seededConditions(physics::nominalSuite().front(), 1), run);
}

TEST(SwapImproveNoKicks, PlaysSwapBenchsKickAblationAndIgnoresTheDrawnKicks) {
  const physics::BenchModel model = physics::loadBenchModel(kRobot);
  const FastTape t = fastTape();
  ASSERT_FALSE(HasFailure());
  // swap-bench --improved --ablate-kicks: the tape as shipped, its line's
  // smoothing and speed-up, prepare's kicks off.
  physics::TapeCondition ablated = physics::preparedCondition(7.2618865958081216);
  ablated.prepare.kicks = false;
  ablated.prepare.sigma2_s2 = t.x[physics::ImproveLayout::kSigma2];
  ablated.prepare.kernels_per_s = t.x[physics::ImproveLayout::kKernels];
  ablated.prepare.loop_blend_s = t.x[physics::ImproveLayout::kLoopBlend];
  const physics::ActuatorTape bench =
      physics::prepareForBench(t.rec, "swap_placed_faster.csv", ablated, model.robot);
  const physics::ActuatorTape judged = physics::improvedTape(model, t.keyframes, t.x, 7.5, false);
  expectSameSamples(bench, judged);
  EXPECT_NEAR(judged.periodS(), 31.0 / 30.0, 1e-9);

  // A draw's kicks are not played: the little kick doubled and moved, the
  // same tape; with kicks the same draw is another tape.
  Eigen::VectorXd drawn = t.x;
  drawn[physics::ImproveLayout::kKickAmplitude + 3] *= 2.0;
  drawn[physics::ImproveLayout::kKickInstant + 3] = 0.5;
  expectSameSamples(judged, physics::improvedTape(model, t.keyframes, drawn, 7.5, false));
  const physics::ActuatorTape with_kicks = physics::improvedTape(model, t.keyframes, t.x, 7.5);
  ASSERT_EQ(with_kicks.samples.size(), judged.samples.size());
  EXPECT_NE(with_kicks.samples, judged.samples);
  EXPECT_NE(physics::improvedTape(model, t.keyframes, drawn, 7.5).samples, with_kicks.samples);
  // withTapeKicks puts the tape's own back: 0.1192 rad (6.83 deg) at 0.898
  // of the period, the little finger's.
  const Eigen::VectorXd back = physics::withTapeKicks(t.keyframes, drawn);
  EXPECT_NEAR(back[physics::ImproveLayout::kKickAmplitude + 3], 0.119199, 1e-6);
  EXPECT_NEAR(back[physics::ImproveLayout::kKickInstant + 3], 0.898119, 1e-6);
  EXPECT_EQ(back.tail(back.size() - 9), drawn.tail(drawn.size() - 9));
}

TEST(SwapImproveNoKicks, TheWrittenTapeSaysKicksOffAndReplaysTheJudgedTape) {
  const physics::BenchModel model = physics::loadBenchModel(kRobot);
  const FastTape t = fastTape();
  ASSERT_FALSE(HasFailure());
  Eigen::VectorXd drawn = t.x;
  drawn[physics::ImproveLayout::kKickAmplitude + 1] = 0.17;  // middle, not played
  const skillsynth::host::Recording written =
      physics::improvedKeyframeTape(t.keyframes, drawn, 7.5, model.robot, false);
  const std::string line = written.comments.back();
  EXPECT_NE(line.find(" s, kicks off, kicks (rad @ period share) 0.0693809@0.112397 "
                      "-0.0901925@0.322808"),
            std::string::npos)
      << line;
  const auto p = physics::improvedPreparation(written, "written.csv");
  ASSERT_TRUE(p.has_value());
  EXPECT_FALSE(p->kicks);
  EXPECT_EQ(p->speedup, 7.2618865958081216);
  // Its keyframes are the tape's, the kicks included.
  EXPECT_EQ(physics::keyframeParams(written, "written.csv"), t.keyframes);
  expectSameSamples(physics::prepareForBench(written, "written.csv",
                                             physics::TapeCondition{"improved", *p}, model.robot),
                    physics::improvedTape(model, t.keyframes, drawn, 7.5, false));
}

// A search without kicks: the kicks' entries drawn but unboxed and not
// played, the result carrying the tape's own.
TEST(SwapImproveNoKicks, ASearchKeepsTheTapesKicks) {
  const physics::BenchModel model = physics::loadBenchModel(kRobot);
  const FastTape t = fastTape();
  ASSERT_FALSE(HasFailure());
  physics::SwapImproveOptions o;
  o.kicks = false;
  o.search.x0 = t.x;
  o.search.x0[physics::ImproveLayout::kKickAmplitude] = 0.0;  // a start's own drawn value
  o.search.budget = 4;
  o.search.population = 2;
  o.search.per_evaluation = 1;
  o.search.sigma0 = 0.2;
  o.search.run_s = 1.0;
  o.search.validate_s = 1.0;
  o.search.validate_every = 1;
  o.search.suite = physics::perturbationSuite(1);
  o.search.seed = 3;
  o.holdout = physics::perturbationSuite(1, 1);
  o.holdout_seeds = 1;
  o.holdout_s = 1.0;
  const physics::SwapImproveResult r = physics::improveSkill(model, t.keyframes, o);
  EXPECT_EQ(r.search.evaluations, 4);
  for (int j = 0; j < physics::kKicks; ++j) {
    EXPECT_EQ(r.best.kick_amplitude_rad[j], t.keyframes[physics::KeyframeLayout::kickAmplitude(j)]);
    EXPECT_EQ(r.best.kick_instant[j], t.keyframes[physics::KeyframeLayout::kickInstant(j)]);
  }
  const auto p = physics::improvedPreparation(r.keyframe_tape, "result.csv");
  ASSERT_TRUE(p.has_value());
  EXPECT_FALSE(p->kicks);
  EXPECT_EQ(physics::keyframeParams(r.keyframe_tape, "result.csv").tail(2 * physics::kKicks),
            t.keyframes.tail(2 * physics::kKicks));
}

// The shipped kick-free tape (config/tapes/swap_placed_sub1s.csv, session
// 12): prepared as its line says, without kicks, one swap per 0.933 s loop
// on the nominal condition from the placed start it was searched and judged
// from, no drop.
TEST(SwapImproveNoKicks, TheShippedSubSecondTapeSwapsOncePerLoopWithoutKicks) {
  const physics::BenchModel model = physics::loadBenchModel(kRobot);
  const ShippedTape t = shippedTape(model, "swap_placed_sub1s.csv");
  ASSERT_FALSE(HasFailure());
  const traj::PrepareOptions& p = t.prepare;
  EXPECT_FALSE(p.kicks);
  EXPECT_NEAR(p.speedup, 8.0867, 1e-4);
  EXPECT_NEAR(p.sigma2_s2, 0.1685, 1e-4);
  EXPECT_NEAR(p.kernels_per_s, 8.175, 1e-3);
  EXPECT_NEAR(p.loop_blend_s, 0.0977, 1e-4);
  // 7.5 s / 8.087 = 0.927 s, played in whole 30 Hz samples: 28 of them.
  EXPECT_NEAR(t.tape.periodS(), 28.0 / 30.0, 1e-9);
  const physics::RunResult r = nominalPlacedRun(model, t.tape, 12.0);
  const physics::SwapCount c = physics::countSwaps(r.trace, 0.0);
  EXPECT_TRUE(r.placement.resting);
  EXPECT_FALSE(c.dropped);
  EXPECT_EQ(r.fault, "none");
  EXPECT_GE(c.swaps, 11);  // 12.9 loops in 12 s, the first counted at 1.26 s (measured: 12)
  EXPECT_LE(c.swaps, 13);
  EXPECT_NEAR(c.mean_period_s, 28.0 / 30.0, 0.03);  // measured 0.9345 s
}

// The weighted searches' tape (config/tapes/swap_placed_sub1s_w.csv,
// session 13, target C's 26/30 held out): prepared as its line says, without
// kicks, one swap per 0.967 s loop on the nominal condition from the placed
// start, no drop.
TEST(SwapImproveNoKicks, TheWeightedSearchesTapeSwapsOncePerLoopWithoutKicks) {
  const physics::BenchModel model = physics::loadBenchModel(kRobot);
  const ShippedTape t = shippedTape(model, "swap_placed_sub1s_w.csv");
  ASSERT_FALSE(HasFailure());
  const traj::PrepareOptions& p = t.prepare;
  EXPECT_FALSE(p.kicks);
  EXPECT_NEAR(p.speedup, 7.9806, 1e-4);
  EXPECT_NEAR(p.sigma2_s2, 0.15054, 1e-5);
  EXPECT_NEAR(p.kernels_per_s, 8.1743, 1e-4);
  EXPECT_NEAR(p.loop_blend_s, 0.0758, 1e-4);
  // 7.5 s / 7.981 = 0.940 s; the loop played is 29 samples of 30 Hz (as
  // the judgement's mean period, 0.967 s).
  EXPECT_NEAR(t.tape.periodS(), 29.0 / 30.0, 1e-9);
  const physics::RunResult r = nominalPlacedRun(model, t.tape, 12.0);
  const physics::SwapCount c = physics::countSwaps(r.trace, 0.0);
  EXPECT_TRUE(r.placement.resting);
  EXPECT_FALSE(c.dropped);
  EXPECT_EQ(r.fault, "none");
  EXPECT_GE(c.swaps, 11);  // 12.4 loops in 12 s, the first counted at 1.20 s (measured: 12)
  EXPECT_LE(c.swaps, 13);
  EXPECT_NEAR(c.mean_period_s, 29.0 / 30.0, 0.03);  // measured 0.9673 s
}

// The shipped tape's large metal pair (training suite, seed 2, session 13's
// first look): after one swap the supervisor faults on a velocity limit, no
// drop; the run names the actuator the fault is about, and a clean run none.
TEST(SwapImproveNoKicks, AVelocityLimitFaultNamesItsActuator) {
  const physics::BenchModel model = physics::loadBenchModel(kRobot);
  const ShippedTape t = shippedTape(model, "swap_placed_sub1s.csv");
  ASSERT_FALSE(HasFailure());
  const physics::ActuatorTape& tape = t.tape;
  physics::RunOptions run;
  run.seconds = 4.0;
  run.start = physics::StartProtocol::kPlaced;
  const std::vector<physics::Perturbation> suite = physics::perturbationSuite(14);
  const auto large = std::find_if(suite.begin(), suite.end(), [](const physics::Perturbation& q) {
    return q.name == "ball_large_metal";
  });
  ASSERT_NE(large, suite.end());
  const physics::RunResult r =
      physics::runBench(model, tape, physics::seededConditions(*large, 2), run);
  EXPECT_EQ(r.fault, "velocity_limit");
  EXPECT_EQ(r.fault_actuator, "middle_prox");
  EXPECT_FALSE(physics::countSwaps(r.trace, 0.0).dropped);
  const physics::RunResult nominal = nominalPlacedRun(model, tape, run.seconds);
  EXPECT_EQ(nominal.fault, "none");
  EXPECT_EQ(nominal.fault_actuator, "");
}

}  // namespace
