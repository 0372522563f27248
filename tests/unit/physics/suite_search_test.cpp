// The suite search's pieces that need no long run: the run scores rank what
// the searches must prefer, the improve parameters reach the tape and the
// prepare options, the speed-up figure's files, and a search in miniature
// (a real bench run per candidate, a few simulated seconds).

#include "skillsynth/host/physics/suite_search.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/physics/improved_preparation.hpp"
#include "skillsynth/host/physics/keyframe_tape.hpp"
#include "skillsynth/host/physics/swap_improve.hpp"
#include "skillsynth/host/physics/swap_plot.hpp"
#include "skillsynth/host/physics/swap_search.hpp"
#include "skillsynth/host/recording.hpp"
#include "skillsynth/host/traj/kicks.hpp"
#include "test_dirs.hpp"

namespace {

namespace physics = skillsynth::host::physics;
namespace fs = std::filesystem;

const std::string kRobot = std::string(skillsynth::test::sourceDir()) + "/config/gifu_hand.yaml";

// A search in miniature: two candidates per generation, one short run each
// on a suite of two, from the initial keyframes, validated every generation.
physics::SuiteSearchOptions miniatureSearch(const physics::BenchModel& model) {
  physics::SuiteSearchOptions o;
  o.budget = 4;
  o.population = 2;
  o.per_evaluation = 2;
  o.validate_every = 1;
  o.run_s = 1.0;
  o.validate_s = 1.0;
  o.sigma0 = 0.05;
  o.suite = physics::perturbationSuite(2);
  physics::keyframeBounds(model.robot, o.lower, o.upper);
  o.x0 = physics::initialKeyframes();
  return o;
}

physics::SwapCount counted(int swaps, double turn_half_turns, int reverse = 0) {
  physics::SwapCount c;
  c.swaps = swaps;
  c.reverse_swaps = reverse;
  c.direction = swaps > 0 ? 1 : 0;
  c.net_turn_rad = turn_half_turns * std::numbers::pi;
  return c;
}

TEST(SwapSearchScore, MoreSwapsAndProgressScoreBetterAndADropWorseThanAny) {
  const double none = physics::scoreSwapRun(counted(0, 0.0), 15.0).f;
  const double halfway = physics::scoreSwapRun(counted(0, 0.5), 15.0).f;
  const double one = physics::scoreSwapRun(counted(1, 1.1), 15.0).f;
  const double two = physics::scoreSwapRun(counted(2, 2.1), 15.0).f;
  EXPECT_DOUBLE_EQ(none, 0.0);
  EXPECT_DOUBLE_EQ(halfway, -0.25);
  EXPECT_LT(two, one);
  EXPECT_LT(one, halfway);
  // Swinging a full turn back costs: the reverse half-turns are no swaps.
  EXPECT_GT(physics::scoreSwapRun(counted(1, 1.1, 2), 15.0).f, one);
  physics::SwapCount drop = counted(2, 2.0);
  drop.dropped = true;
  drop.drop_t_s = 14.0;
  physics::SwapCount early = drop;
  early.drop_t_s = 1.0;
  EXPECT_GT(physics::scoreSwapRun(drop, 15.0).f, none);  // two swaps and a drop: worse than holding
  EXPECT_GT(physics::scoreSwapRun(early, 15.0).f, physics::scoreSwapRun(drop, 15.0).f);
}

// `swaps` swaps at first_s, first_s + period_s, ... (the detector's events),
// swaps per minute over a run of run_s as the detector counts them.
physics::SwapCount swapsAt(int swaps, double first_s, double period_s, double run_s) {
  physics::SwapCount c = counted(swaps, swaps);
  for (int i = 0; i < swaps; ++i) {
    c.events.push_back({first_s + i * period_s, i + 1});
  }
  c.swaps_per_minute = 60.0 * swaps / run_s;
  return c;
}

TEST(SwapImproveScore, PaceCountsOnlyWithoutADrop) {
  physics::RunResult ok;
  ok.fault = "none";
  // 30 s of a 1.5 s loop: 20 loops, 10 swaps needed for the pace alone.
  const physics::SwapCount fast = swapsAt(20, 0.75, 1.5, 30.0);
  const physics::SwapCount slow = swapsAt(10, 1.5, 3.0, 30.0);
  EXPECT_DOUBLE_EQ(fast.swaps_per_minute, 40.0);
  EXPECT_DOUBLE_EQ(physics::improveRunScore(fast, ok, 30.0, 1.5), -4.0);
  EXPECT_DOUBLE_EQ(physics::improveRunScore(slow, ok, 30.0, 1.5), -2.0);
  physics::SwapCount dropped = fast;
  dropped.dropped = true;
  dropped.drop_t_s = 29.0;
  EXPECT_GT(physics::improveRunScore(dropped, ok, 30.0, 1.5),
            physics::improveRunScore(counted(0, 0), ok, 30.0, 1.5));
  physics::RunResult fault = ok;
  fault.fault = "tracking";
  EXPECT_DOUBLE_EQ(physics::improveRunScore(slow, fault, 30.0, 1.5), 15.0);
}

// Session 9's case, stage 6.8 (a 1.10 s loop, runs of 8 s): a candidate that
// swaps at swap_placed_fast.csv's 49 a minute in three runs and loses a ball
// at once in the fourth must beat one that holds the balls still in all four.
TEST(SwapImproveScore, HoldingTheBallsStillLosesToSwappingWithOneDrop) {
  physics::RunResult ok;
  ok.fault = "none";
  const double run_s = 8.0;
  const double loop_s = 7.5 / 6.8;
  physics::SwapCount swapping = swapsAt(6, 1.2, 1.2, run_s);
  swapping.swaps_per_minute = 49.0;
  physics::SwapCount lost = counted(0, 0.0);
  lost.dropped = true;
  lost.drop_t_s = 0.0;
  const physics::SwapCount still = counted(0, 0.0);
  const auto mean4 = [](double a, double b, double c, double d) { return (a + b + c + d) / 4.0; };

  // Without the loop's pace (a period of 0 asks for none): the defect. Still
  // scores 0, the swapping candidate (3 x -4.9 + 15) / 4 = +0.075.
  const double swap_old = physics::improveRunScore(swapping, ok, run_s, 0.0);
  const double lost_old = physics::improveRunScore(lost, ok, run_s, 0.0);
  EXPECT_DOUBLE_EQ(swap_old, -4.9);
  EXPECT_DOUBLE_EQ(lost_old, 15.0);
  EXPECT_NEAR(mean4(swap_old, swap_old, swap_old, lost_old), 0.075, 1e-12);
  EXPECT_DOUBLE_EQ(physics::improveRunScore(still, ok, run_s, 0.0), 0.0);

  // With it: 8 s of a 1.10 s loop need 3.6 swaps; six swaps spread over the
  // run need nothing more, no swap scores the stall's 8.
  const double swap_new = physics::improveRunScore(swapping, ok, run_s, loop_s);
  const double still_new = physics::improveRunScore(still, ok, run_s, loop_s);
  EXPECT_DOUBLE_EQ(physics::improveSwapShortfall(swapping, run_s, loop_s), 0.0);
  EXPECT_DOUBLE_EQ(swap_new, -4.9);
  EXPECT_DOUBLE_EQ(still_new, physics::kImproveStallScore);
  EXPECT_LT(mean4(swap_new, swap_new, swap_new, physics::improveRunScore(lost, ok, run_s, loop_s)),
            mean4(still_new, still_new, still_new, still_new));
  // No drop still outweighs any pace: a ball lost in the run's last instant
  // (10) is worse than a run that never swaps.
  physics::SwapCount late = swapping;
  late.dropped = true;
  late.drop_t_s = run_s;
  EXPECT_DOUBLE_EQ(physics::improveRunScore(late, ok, run_s, loop_s), 10.0);
  EXPECT_GT(physics::improveRunScore(late, ok, run_s, loop_s), still_new);
}

// The ways to game a count over the whole run: swap fast and then hold still,
// or swap in fewer loops than the tape plays.
TEST(SwapImproveScore, TooFewSwapsFailInProportionAndAStallLateCounts) {
  physics::RunResult ok;
  ok.fault = "none";
  const double run_s = 8.0;
  const double loop_s = 1.0;  // 8 loops: 4 swaps needed, 2 of them in the last 4 s
  // Five swaps in the first 4 s, then none: the whole run has enough, its
  // second half none, so it scores the full stall less its pace.
  const physics::SwapCount stalled = swapsAt(5, 0.5, 0.8, run_s);
  EXPECT_DOUBLE_EQ(physics::improveSwapShortfall(stalled, run_s, loop_s), 1.0);
  EXPECT_DOUBLE_EQ(physics::improveRunScore(stalled, ok, run_s, loop_s), 8.0 - 3.75);
  // Four swaps a loop apart from 1 s: enough in both halves, the pace alone.
  const physics::SwapCount steady = swapsAt(4, 1.0, 2.0, run_s);
  EXPECT_DOUBLE_EQ(physics::improveSwapShortfall(steady, run_s, loop_s), 0.0);
  EXPECT_DOUBLE_EQ(physics::improveRunScore(steady, ok, run_s, loop_s), -3.0);
  EXPECT_LT(physics::improveRunScore(steady, ok, run_s, loop_s),
            physics::improveRunScore(stalled, ok, run_s, loop_s));
  // One swap (at 5 s) where four are needed: 3/4 short over the run, 1/2 in
  // its second half; the larger counts: 8 x 0.75 - 0.75.
  const physics::SwapCount one = swapsAt(1, 5.0, 1.0, run_s);
  EXPECT_DOUBLE_EQ(physics::improveSwapShortfall(one, run_s, loop_s), 0.75);
  EXPECT_DOUBLE_EQ(physics::improveRunScore(one, ok, run_s, loop_s), 6.0 - 0.75);
  // Every swap more scores better, from none to enough.
  double previous = physics::improveRunScore(counted(0, 0.0), ok, run_s, loop_s);
  for (int n = 1; n <= 8; ++n) {
    const double f = physics::improveRunScore(swapsAt(n, 0.5, 1.0, run_s), ok, run_s, loop_s);
    EXPECT_LT(f, previous) << n << " swaps";
    previous = f;
  }
}

TEST(SwapImprove, ParametersReachTheTapeAndThePrepareOptions) {
  const physics::BenchModel model = physics::loadBenchModel(kRobot);
  const Eigen::VectorXd keyframes = physics::initialKeyframes();
  Eigen::VectorXd x = physics::improveStart(keyframes, 2.0);
  EXPECT_DOUBLE_EQ(physics::decodeImprove(x).alpha, 2.0);
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
  physics::improveBounds(8.0, lower, upper);
  EXPECT_TRUE((x.array() >= lower.array()).all() && (x.array() <= upper.array()).all());
  EXPECT_DOUBLE_EQ(std::exp2(upper[physics::ImproveLayout::kAlpha]), 8.0);
  x[physics::ImproveLayout::kKickAmplitude + 2] = 0.15;  // ring_prox
  x[physics::ImproveLayout::kKickInstant + 2] = 0.4;
  x[physics::ImproveLayout::kSigma2] = 0.05;
  x[physics::ImproveLayout::kKernels] = 12.0;
  const auto options = physics::improvedPrepareOptions(x);
  EXPECT_DOUBLE_EQ(options.speedup, 2.0);
  EXPECT_DOUBLE_EQ(options.sigma2_s2, 0.05);
  EXPECT_DOUBLE_EQ(options.kernels_per_s, 12.0);
  EXPECT_TRUE(options.loop && options.kicks && options.smooth);
  const auto rec = physics::improvedKeyframeTape(keyframes, x, 7.5, model.robot);
  skillsynth::host::traj::KickDetection detection;
  detection.threshold_rad = 4.5 * std::numbers::pi / 180.0;
  detection.rate_hz = 30.0;
  bool ring_at_90 = false;
  for (const auto& k :
       skillsynth::host::traj::detectKicks(skillsynth::host::valuesRad(rec), detection)) {
    ring_at_90 = ring_at_90 || (rec.columns[static_cast<std::size_t>(k.joint)] == "ring_prox_deg" &&
                                k.sample == 90);
  }
  EXPECT_TRUE(ring_at_90);
  // Sped up twice: the played loop is half as long.
  const physics::ActuatorTape played = physics::improvedTape(model, keyframes, x, 7.5);
  ASSERT_FALSE(played.samples.empty());
  EXPECT_NEAR(played.periodS(), 7.5 / 2.0, 0.1);
}

TEST(SwapImprove, FreeKeyframesAndTheLoopBlendReachTheTape) {
  const physics::BenchModel model = physics::loadBenchModel(kRobot);
  const Eigen::VectorXd keyframes = physics::initialKeyframes();
  Eigen::VectorXd x = physics::improveStart(keyframes, 4.0, true);
  ASSERT_EQ(x.size(), 63);
  EXPECT_EQ(physics::ImproveLayout::kFreeKeyframes, 51);
  EXPECT_TRUE(physics::decodeImprove(x).free_keyframes);
  EXPECT_FALSE(physics::decodeImprove(physics::improveStart(keyframes, 4.0)).free_keyframes);
  EXPECT_DOUBLE_EQ(physics::decodeImprove(x).loop_blend_s, 0.3);  // prepare's default
  EXPECT_THROW((void)physics::decodeImprove(Eigen::VectorXd::Zero(20)), std::invalid_argument);
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
  physics::improveBoundsWithKeyframes(8.0, model.robot, lower, upper);
  ASSERT_EQ(lower.size(), 63);
  EXPECT_TRUE((x.array() >= lower.array()).all() && (x.array() <= upper.array()).all());
  EXPECT_DOUBLE_EQ(upper[physics::ImproveLayout::kLoopBlend], 0.5);
  // Unchanged, the keyframes come back as they were.
  EXPECT_TRUE(physics::improvedKeyframes(keyframes, x).isApprox(keyframes));
  // The little finger's proximal angle of keyframe 2 moved by 0.2 rad.
  const int at = physics::KeyframeLayout::angle(2, 10);
  x[physics::ImproveLayout::kKeyframeBase + at] += 0.2;
  EXPECT_NEAR(physics::improvedKeyframes(keyframes, x)[at], keyframes[at] + 0.2, 1e-12);
  // No loop blend: the played loop's last sample is the smooth curve's, not
  // a straight line to the first.
  x[physics::ImproveLayout::kLoopBlend] = 0.0;
  EXPECT_DOUBLE_EQ(physics::improvedPrepareOptions(x).loop_blend_s, 0.0);
  const physics::ActuatorTape played = physics::improvedTape(model, keyframes, x, 7.5);
  ASSERT_FALSE(played.samples.empty());
  EXPECT_NEAR(played.periodS(), 7.5 / 4.0, 0.05);
  const Eigen::VectorXd k = physics::improvedKeyframes(keyframes, x);
  const auto rec = physics::keyframeTape(k, 7.5, model.robot, "test");
  EXPECT_EQ(physics::keyframeParams(rec, "test").size(), physics::KeyframeLayout::dimension());
  EXPECT_NEAR(physics::keyframeParams(rec, "test")[at], keyframes[at] + 0.2, 1e-5);
}

// The tape the speed curriculum found (config/tapes/swap_faster.csv, its
// prepare options from its swap-improve comment): one swap per 1.19 s loop
// on the nominal condition, no drop, from the rest start it was searched
// and judged from (from the placed start it drops: docs/physics.md).
TEST(SwapImprove, TheCurriculumsTapeSwapsOncePerLoopAtAlpha6) {
  const physics::BenchModel model = physics::loadBenchModel(kRobot);
  const std::string path =
      std::string(skillsynth::test::sourceDir()) + "/config/tapes/swap_faster.csv";
  const Eigen::VectorXd keyframes =
      physics::keyframeParams(skillsynth::host::readRecording(path), path);
  Eigen::VectorXd x = physics::improveStart(keyframes, 6.284);
  x[physics::ImproveLayout::kSigma2] = 0.2397;
  x[physics::ImproveLayout::kKernels] = 7.986;
  x[physics::ImproveLayout::kLoopBlend] = 0.2257;
  const physics::ActuatorTape tape = physics::improvedTape(model, keyframes, x, 7.5);
  ASSERT_FALSE(tape.samples.empty());
  EXPECT_NEAR(tape.periodS(), 1.2, 0.02);
  physics::RunOptions run;
  run.seconds = 12.0;
  run.start = physics::StartProtocol::kRest;
  const physics::RunResult r = physics::runBench(
      model, tape, physics::seededConditions(physics::nominalSuite().front(), 1), run);
  const physics::SwapCount c = physics::countSwaps(r.trace, 0.0);
  EXPECT_FALSE(c.dropped);
  EXPECT_EQ(r.fault, "none");
  EXPECT_GE(c.swaps, 8);  // 10 loops in 12 s, the first count 0.35 rad past the half-turn
  EXPECT_LE(c.swaps, 10);
  EXPECT_NEAR(c.mean_period_s, 1.2, 0.1);
}

/// A shipped improved tape prepared as its `# swap-improve:` line says, and
/// its nominal run of 12 s from the placed start it was searched from.
struct ImprovedNominalRun {
  skillsynth::host::traj::PrepareOptions prepare;
  physics::ActuatorTape tape;
  physics::RunResult run;
  physics::SwapCount count;
};

ImprovedNominalRun playImprovedNominal(const physics::BenchModel& model, const std::string& file) {
  const std::string path = std::string(skillsynth::test::sourceDir()) + "/config/tapes/" + file;
  const skillsynth::host::Recording rec = skillsynth::host::readRecording(path);
  ImprovedNominalRun out;
  const auto prepare = physics::improvedPreparation(rec, path);
  if (!prepare) {
    ADD_FAILURE() << path << " has no swap-improve line";
    return out;
  }
  out.prepare = *prepare;
  out.tape = physics::prepareForBench(rec, path, physics::TapeCondition{"improved", *prepare},
                                      model.robot);
  physics::RunOptions run;
  run.seconds = 12.0;
  run.start = physics::StartProtocol::kPlaced;
  out.run = physics::runBench(model, out.tape,
                              physics::seededConditions(physics::nominalSuite().front(), 1), run);
  out.count = physics::countSwaps(out.run.trace, 0.0);
  return out;
}

// The placed-start curriculum's tape (config/tapes/swap_placed_fast.csv,
// session 9): one swap per 1.2 s loop on the nominal condition from the
// placed start it was searched and judged from, no drop.
TEST(SwapImprove, ThePlacedCurriculumsTapeSwapsOncePerLoopAtAlpha6) {
  const physics::BenchModel model = physics::loadBenchModel(kRobot);
  const ImprovedNominalRun p = playImprovedNominal(model, "swap_placed_fast.csv");
  ASSERT_FALSE(HasFailure());
  EXPECT_NEAR(p.prepare.speedup, 6.356, 1e-3);
  EXPECT_NEAR(p.prepare.sigma2_s2, 0.0865, 1e-4);
  EXPECT_NEAR(p.prepare.kernels_per_s, 8.150, 1e-3);
  EXPECT_NEAR(p.prepare.loop_blend_s, 0.1289, 1e-4);
  // 7.5 s / 6.356 = 1.18 s, played in whole 30 Hz samples: 36 of them.
  EXPECT_NEAR(p.tape.periodS(), 1.2, 1e-9);
  EXPECT_TRUE(p.run.placement.resting);
  EXPECT_FALSE(p.count.dropped);
  EXPECT_EQ(p.run.fault, "none");
  EXPECT_GE(p.count.swaps, 8);  // 10 loops in 12 s, the first counted at 1.5 s (measured: 9)
  EXPECT_LE(p.count.swaps, 10);
  EXPECT_NEAR(p.count.mean_period_s, 1.2, 0.1);
}

// Session 10's curriculum from swap_placed_fast.csv: one swap per 1.03 s loop
// from the placed start.
TEST(SwapImprove, TheSecondPlacedCurriculumsTapeSwapsOncePerLoopAtAlpha7) {
  const physics::BenchModel model = physics::loadBenchModel(kRobot);
  const ImprovedNominalRun p = playImprovedNominal(model, "swap_placed_faster.csv");
  ASSERT_FALSE(HasFailure());
  EXPECT_NEAR(p.prepare.speedup, 7.262, 1e-3);
  EXPECT_NEAR(p.prepare.sigma2_s2, 0.1054, 1e-4);
  EXPECT_NEAR(p.prepare.kernels_per_s, 8.157, 1e-3);
  EXPECT_NEAR(p.prepare.loop_blend_s, 0.0994, 1e-4);
  // 7.5 s / 7.262 = 1.033 s, played in whole 30 Hz samples: 31 of them.
  EXPECT_NEAR(p.tape.periodS(), 31.0 / 30.0, 1e-9);
  EXPECT_TRUE(p.run.placement.resting);
  EXPECT_FALSE(p.count.dropped);
  EXPECT_EQ(p.run.fault, "none");
  EXPECT_GE(p.count.swaps, 10);  // 11.6 loops in 12 s, the first counted at 1.3 s (measured: 11)
  EXPECT_LE(p.count.swaps, 12);
  EXPECT_NEAR(p.count.mean_period_s, 31.0 / 30.0, 0.05);
}

// The judgement of a tape alone (budget 0): the start is the result, so the
// held-out suite is played once and both figures are those runs.
TEST(SwapImprove, ABudgetOfZeroPlaysTheHeldOutSuiteOnce) {
  const physics::BenchModel model = physics::loadBenchModel(kRobot);
  const std::string path =
      std::string(skillsynth::test::sourceDir()) + "/config/tapes/swap_placed.csv";
  const Eigen::VectorXd keyframes =
      physics::keyframeParams(skillsynth::host::readRecording(path), path);
  physics::SwapImproveOptions o;
  o.search.x0 = physics::improveStart(keyframes, 2.5);
  o.search.budget = 0;
  o.search.suite = physics::perturbationSuite(1);
  o.search.validate_s = 1.0;
  o.holdout = physics::perturbationSuite(1, 1);
  o.holdout_seeds = 1;
  o.holdout_s = 4.0;
  const physics::SwapImproveResult r = physics::improveSkill(model, keyframes, o);
  EXPECT_EQ(r.search.evaluations, 0);
  EXPECT_NEAR(r.best.alpha, 2.5, 1e-12);
  ASSERT_EQ(r.start.runs, 2);  // nominal + the one held-out perturbation
  EXPECT_EQ(r.holdout.runs, r.start.runs);
  EXPECT_EQ(r.holdout.clean_runs, r.start.clean_runs);
  EXPECT_EQ(r.holdout.swaps, r.start.swaps);
  EXPECT_EQ(r.holdout.reference_swaps, r.start.reference_swaps);
  // Two runs of 4 s, each after its settling (1.5 s per placement try): one
  // pass, not two.
  EXPECT_GE(r.holdout_simulated_s, 2 * (4.0 + 1.5) - 0.01);
  EXPECT_LT(r.holdout_simulated_s, 2 * 4.0 + 2 * 9 * 1.5);
  double once = 0.0;
  const physics::SuiteValidation again =
      physics::validateOnSuite(model, physics::improvedTape(model, keyframes, o.search.x0, 7.5),
                               o.holdout, 1, 4.0, &once, o.search.run_base);
  EXPECT_NEAR(r.holdout_simulated_s, once, 1e-9);
  EXPECT_EQ(again.swaps, r.holdout.swaps);
}

// swap-improve --weight: the weights reach each candidate's mean. The same
// seed draws the same first generation, on every condition of a suite of
// four, whose mean f is then linear in the runs' mean scores: L the large
// metal balls', R the sum of the other four's. Unweighted (R + L) / 5, with
// the large balls weighted 3 (R + 3L) / 7, so weighted 2 it must be
// (R + 2L) / 6, as weightedRunMean says.
TEST(SwapImprove, AWeightedSearchMeansEachCandidatesRunsByTheirWeights) {
  const physics::BenchModel model = physics::loadBenchModel(kRobot);
  const std::string path =
      std::string(skillsynth::test::sourceDir()) + "/config/tapes/swap_placed.csv";
  const Eigen::VectorXd keyframes =
      physics::keyframeParams(skillsynth::host::readRecording(path), path);
  const auto generationMeanF = [&](const std::map<std::string, double>& weights) {
    physics::SwapImproveOptions o;
    o.search.x0 = physics::improveStart(keyframes, 5.0);  // 1.5 s loops
    o.search.budget = 2;
    o.search.population = 2;
    o.search.per_evaluation = 5;
    o.search.sigma0 = 0.2;
    o.search.run_s = 2.5;
    o.search.validate_s = 1.0;
    o.search.suite = physics::perturbationSuite(4);
    o.search.seed = 5;
    o.search.weights = weights;
    o.holdout = physics::perturbationSuite(1, 1);
    o.holdout_seeds = 1;
    o.holdout_s = 1.0;
    double mean_f = 0.0;
    std::vector<std::string> conditions;
    (void)physics::improveSkill(model, keyframes, o, [&](const physics::SuiteSearchProgress& p) {
      if (p.generation == 1) {
        mean_f = p.generation_mean_f;
        conditions = p.conditions;
      }
    });
    EXPECT_EQ(conditions,
              (std::vector<std::string>{"nominal", "balls_shifted_x", "balls_staggered_y",
                                        "ball_coated_metal", "ball_large_metal"}));
    return mean_f;
  };
  const double plain = generationMeanF({});
  const double large3 = generationMeanF({{"ball_large_metal", 3.0}});
  const double large2 = generationMeanF({{"ball_large_metal", 2.0}});
  const double large = (7.0 * large3 - 5.0 * plain) / 2.0;
  const double others = 5.0 * plain - large;
  EXPECT_NEAR(large2, (others + 2.0 * large) / 6.0, 1e-9);
  // The large balls score apart from the others' mean, so the weight matters.
  EXPECT_GT(std::abs(large - others / 4.0), 0.1) << large << " vs " << others / 4.0;
}

TEST(SwapPlot, DataAndScriptOfTheSpeedupFigure) {
  const fs::path dir = fs::temp_directory_path() / ("swap_plot_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string script = physics::writeSpeedupPlotFiles(
      {{1.0, 8.0, 1.0}, {2.5, 20.0, 13.0 / 14.0}}, "title 'x'", dir.string(), "/tmp/out.png");
  std::ifstream in(dir / "speedup.dat");
  std::stringstream data;
  data << in.rdbuf();
  EXPECT_NE(data.str().find("1 8 1\n"), std::string::npos) << data.str();
  EXPECT_NE(data.str().find("2.5 20 0.928571"), std::string::npos) << data.str();
  EXPECT_NE(script.find("set output '/tmp/out.png'"), std::string::npos);
  EXPECT_NE(script.find("'title ''x'''"), std::string::npos) << script;
  EXPECT_NE(script.find("axes x1y2"), std::string::npos);
  fs::remove_all(dir);
  EXPECT_THROW(physics::plotSpeedup({}, "t", (dir / "x.png").string()), std::invalid_argument);
}

// A search in miniature: two candidates per generation, one short run each,
// on a suite of two; every point is played for real.
TEST(SuiteSearch, PlaysTheStartAndTheMeanOnTheWholeSuiteAndKeepsTheBest) {
  const physics::BenchModel model = physics::loadBenchModel(kRobot);
  physics::SuiteSearchOptions o = miniatureSearch(model);
  physics::SuiteSearchProblem problem;
  int tapes = 0;
  problem.tape = [&](const Eigen::VectorXd& x) {
    ++tapes;
    return physics::keyframeCandidateTape(model, x, 7.5);
  };
  std::vector<std::vector<std::string>> seen;
  int runs = 0;
  std::vector<double> periods_s;
  problem.run_score = [&](const physics::SwapCount& c, const physics::RunResult&, double s,
                          double tape_period_s) {
    ++runs;
    periods_s.push_back(tape_period_s);
    return physics::scoreSwapRun(c, s).f;
  };
  std::vector<int> generations;
  const physics::SuiteSearchResult r =
      physics::searchOverSuite(model, o, problem, [&](const physics::SuiteSearchProgress& p) {
        generations.push_back(p.generation);
        seen.push_back(p.conditions);
        EXPECT_TRUE(p.validated);
        EXPECT_EQ(p.validation.runs, 3);  // nominal + the suite of two
        EXPECT_GE(p.best.merit(), p.validation.merit());
      });
  EXPECT_EQ(generations, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(r.evaluations, 4);
  EXPECT_EQ(runs, 4 * 2);  // per candidate: nominal + one of the suite in turn
  // Each run's score is told the loop of the tape it played (7.5 s at alpha 1).
  ASSERT_EQ(periods_s.size(), 8U);
  for (const double p : periods_s) {
    EXPECT_NEAR(p, 7.5, 0.1);
  }
  ASSERT_EQ(seen.size(), 3U);
  EXPECT_EQ(seen[1], (std::vector<std::string>{"nominal", "balls_shifted_x"}));
  EXPECT_EQ(seen[2], (std::vector<std::string>{"nominal", "balls_staggered_y"}));
  EXPECT_EQ(tapes, 1 + 4 + 2);  // the start, the candidates, the mean twice
  EXPECT_EQ(r.best.runs, 3);
  EXPECT_GT(r.simulated_s, 0.0);
  o.per_evaluation = 0;
  EXPECT_THROW((void)physics::searchOverSuite(model, o, problem), std::invalid_argument);
  o.per_evaluation = 2;
  o.weights = {{"ball_styrofoam", 2.0}};  // not in the suite of two
  EXPECT_THROW((void)physics::searchOverSuite(model, o, problem), std::invalid_argument);
  o.weights = {{"balls_shifted_x", 0.0}};
  EXPECT_THROW((void)physics::searchOverSuite(model, o, problem), std::invalid_argument);
}

TEST(SuiteSearch, AWeightedConditionCountsItsWeightInTheCandidatesMean) {
  const std::vector<std::string> names{"nominal", "ball_styrofoam", "ball_large_metal"};
  const std::vector<double> scores{-4.0, 2.7, 2.5};
  EXPECT_DOUBLE_EQ(physics::weightedRunMean(names, scores, {}), (-4.0 + 2.7 + 2.5) / 3.0);
  EXPECT_DOUBLE_EQ(physics::weightedRunMean(names, scores, {{"ball_styrofoam", 3.0}}),
                   (-4.0 + 3.0 * 2.7 + 2.5) / 5.0);
  // A Styrofoam drop 1.2 s later (0.1 in its score in a 12 s run) outranks a
  // nominal run 0.4 half-turns further on (0.2) only when weighted.
  const std::vector<double> later{-4.0, 2.6, 2.5};
  const std::vector<double> further{-4.2, 2.7, 2.5};
  EXPECT_GT(physics::weightedRunMean(names, later, {}),
            physics::weightedRunMean(names, further, {}));
  const std::map<std::string, double> w{{"ball_styrofoam", 3.0}, {"ball_large_metal", 3.0}};
  EXPECT_LT(physics::weightedRunMean(names, later, w), physics::weightedRunMean(names, further, w));
  EXPECT_THROW((void)physics::weightedRunMean(names, {1.0}, {}), std::invalid_argument);
}

TEST(SuiteSearch, AWeightNamesAConditionOfTheSuiteAndIsPositive) {
  const std::vector<physics::Perturbation> suite = physics::perturbationSuite(14);
  std::map<std::string, double> w;
  physics::parseConditionWeight("ball_styrofoam=3", suite, w);
  physics::parseConditionWeight("nominal=0.5", suite, w);
  EXPECT_EQ(w, (std::map<std::string, double>{{"ball_styrofoam", 3.0}, {"nominal", 0.5}}));
  for (const char* bad :
       {"ball_styrofoam", "=3", "ball_styrofoam=", "ball_styrofoam=0", "ball_styrofoam=-1",
        "ball_styrofoam=3x", "ball_styrofoam=inf", "no_such_ball=2"}) {
    EXPECT_THROW(physics::parseConditionWeight(bad, suite, w), skillsynth::host::InputError) << bad;
  }
  // Suite 3 does not hold the Styrofoam balls.
  EXPECT_THROW(physics::parseConditionWeight("ball_styrofoam=3", physics::perturbationSuite(3), w),
               skillsynth::host::InputError);
  try {
    physics::parseConditionWeight("ball_styrofoam=-1", suite, w);
  } catch (const skillsynth::host::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ball_styrofoam=-1"), std::string::npos);
  }
  EXPECT_EQ(w.size(), 2U);
}

// Checkpoints: the start's tape first, then only validations that beat every
// earlier one, the last the result; the provenance repeats the weights.
TEST(SwapSearch, CheckpointsHandOutEachNewBestValidatedTapeTheLastTheResult) {
  const physics::BenchModel model = physics::loadBenchModel(kRobot);
  const std::string from =
      std::string(skillsynth::test::sourceDir()) + "/config/tapes/swap_fast.csv";
  physics::SwapSearchOptions o;
  o.x0 = physics::keyframeParams(skillsynth::host::readRecording(from), from);
  o.speedup = 2.5;
  o.period_s = 7.5;
  o.periods = 0.4;  // 1.2 s played
  o.validate_periods = 0.4;
  o.suite = physics::perturbationSuite(1);
  o.per_evaluation = 2;
  o.population = 2;
  o.budget = 4;
  o.validate_every = 1;
  o.sigma0 = 0.2;
  o.weights = {{"balls_shifted_x", 2.0}};
  o.from = from;
  std::vector<int> generations;
  std::vector<double> merits;
  skillsynth::host::Recording last;
  o.checkpoint = [&](const skillsynth::host::Recording& tape,
                     const physics::SwapSearchProgress& p) {
    generations.push_back(p.generation);
    merits.push_back(p.validation.merit());
    last = tape;
  };
  int validations = 0;
  const physics::SwapSearchResult r = physics::searchSwapTape(
      model, o, [&](const physics::SwapSearchProgress& p) { validations += p.validated ? 1 : 0; });
  EXPECT_EQ(validations, 3);  // the start and both generations
  ASSERT_FALSE(generations.empty());
  EXPECT_EQ(generations.front(), 0);
  for (std::size_t i = 1; i < merits.size(); ++i) {
    EXPECT_GT(merits[i], merits[i - 1]);
    EXPECT_GT(generations[i], generations[i - 1]);
  }
  EXPECT_DOUBLE_EQ(merits.back(), r.best.merit());
  EXPECT_EQ(physics::keyframeParams(last, "checkpoint"), r.best_x);
  EXPECT_EQ(skillsynth::host::formatRecording(last), skillsynth::host::formatRecording(r.tape));
  ASSERT_FALSE(r.tape.comments.empty());
  EXPECT_NE(r.tape.comments.front().find("--weight balls_shifted_x=2"), std::string::npos);
  EXPECT_NE(r.tape.comments.front().find("--from " + from), std::string::npos);
}

// With validate_best_draw the best draw since the last validation is played
// on the suite too, and can be the result.
TEST(SuiteSearch, TheBestDrawSinceTheLastValidationIsValidatedToo) {
  const physics::BenchModel model = physics::loadBenchModel(kRobot);
  physics::SuiteSearchOptions o = miniatureSearch(model);
  o.validate_every = 2;
  o.validate_best_draw = true;
  physics::SuiteSearchProblem problem;
  std::vector<Eigen::VectorXd> played;
  problem.tape = [&](const Eigen::VectorXd& x) {
    played.push_back(x);
    return physics::keyframeCandidateTape(model, x, 7.5);
  };
  problem.run_score = [](const physics::SwapCount& c, const physics::RunResult&, double s, double) {
    return physics::scoreSwapRun(c, s).f;
  };
  std::vector<double> best_f;
  std::vector<physics::SuiteSearchProgress> seen;
  const physics::SuiteSearchResult r =
      physics::searchOverSuite(model, o, problem, [&](const physics::SuiteSearchProgress& p) {
        if (p.generation > 0) {
          best_f.push_back(p.generation_best_f);
        }
        seen.push_back(p);
      });
  ASSERT_EQ(seen.size(), 3U);
  EXPECT_FALSE(seen[0].draw_validated);
  EXPECT_FALSE(seen[1].validated);
  EXPECT_FALSE(seen[1].draw_validated);
  ASSERT_TRUE(seen[2].draw_validated);  // over both generations since the start
  EXPECT_DOUBLE_EQ(seen[2].draw_f, std::min(best_f[0], best_f[1]));
  EXPECT_EQ(seen[2].draw_validation.runs, 3);
  EXPECT_TRUE((seen[2].draw.array() >= o.lower.array()).all());
  EXPECT_TRUE((seen[2].draw.array() <= o.upper.array()).all());
  // The start, 4 candidates, the mean and the draw.
  ASSERT_EQ(played.size(), 1U + 4U + 2U);
  EXPECT_EQ(played.back(), seen[2].draw);
  const double merit = std::max(
      {seen[0].validation.merit(), seen[2].validation.merit(), seen[2].draw_validation.merit()});
  EXPECT_DOUBLE_EQ(r.best.merit(), merit);
  EXPECT_EQ(seen[2].best_x, r.best_x);
  if (seen[2].draw_validation.merit() == merit && seen[0].validation.merit() < merit &&
      seen[2].validation.merit() < merit) {
    EXPECT_EQ(r.best_x, seen[2].draw);
  }
}

TEST(SwapSearch, ACandidateJudgedAtASpeedUpPlaysTheBenchsConditionThree) {
  const physics::BenchModel model = physics::loadBenchModel(kRobot);
  const Eigen::VectorXd x = physics::initialKeyframes();
  const physics::ActuatorTape raw = physics::keyframeCandidateTape(model, x, 7.5);
  const physics::ActuatorTape fast = physics::keyframeCandidateTape(model, x, 7.5, 2.5);
  EXPECT_NEAR(raw.periodS(), 7.5, 0.1);
  EXPECT_NEAR(fast.periodS(), 3.0, 0.1);  // 7.5 s / 2.5
  // The same as swap-bench --speedup 2.5 prepares it.
  const physics::ActuatorTape bench =
      physics::prepareForBench(physics::keyframeTape(x, 7.5, model.robot, "t"), "t",
                               physics::preparedCondition(2.5), model.robot);
  ASSERT_EQ(bench.samples.size(), fast.samples.size());
  EXPECT_EQ(bench.samples[10], fast.samples[10]);
}

TEST(SwapSuite, ACleanRunMustSwapMoreThanHalfWhatTheNominalDoes) {
  EXPECT_EQ(physics::requiredSwaps(0), 1);  // a nominal that never swaps: nothing is clean
  EXPECT_EQ(physics::requiredSwaps(1), 1);
  EXPECT_EQ(physics::requiredSwaps(2), 2);
  EXPECT_EQ(physics::requiredSwaps(19), 10);
  EXPECT_EQ(physics::requiredSwaps(20), 11);
  physics::RunScore r;
  r.run.fault = "none";
  r.required_swaps = physics::requiredSwaps(19);
  r.count = counted(0, 0.0);  // the balls never moved (the Styrofoam case)
  EXPECT_FALSE(r.clean());
  r.count = counted(9, 9.2);
  EXPECT_FALSE(r.clean());
  r.count = counted(10, 10.3);
  EXPECT_TRUE(r.clean());
  r.count.dropped = true;  // swapped enough, then dropped
  EXPECT_FALSE(r.clean());
  r.count.dropped = false;
  r.run.fault = "tracking";
  EXPECT_FALSE(r.clean());
}

TEST(SuiteSearch, ValidationCountsCleanRunsOverNominalAndSuiteTimesSeeds) {
  const physics::BenchModel model = physics::loadBenchModel(kRobot);
  double simulated = 0.0;
  const physics::SuiteValidation v = physics::validateOnSuite(
      model, physics::keyframeCandidateTape(model, physics::initialKeyframes(), 7.5),
      physics::perturbationSuite(1), 2, 0.5, &simulated);
  EXPECT_EQ(v.runs, 4);
  // Half a second swaps nothing, so no run is clean: a clean run must swap.
  EXPECT_EQ(v.reference_swaps, 0);
  EXPECT_EQ(v.clean_runs, 0);
  // Settling + the tape per run, plus the placed start's tries: at most 17
  // settlings of 1.52 s each.
  EXPECT_GE(simulated, 4 * (1.5 + 0.5) - 0.05);
  EXPECT_LE(simulated, 4 * (1.5 + 0.5 + 17 * 1.52) + 0.05);
  const physics::SuiteValidation refused =
      physics::validateOnSuite(model, {}, physics::perturbationSuite(1), 1, 0.5);
  EXPECT_EQ(refused.runs, 2);
  EXPECT_EQ(refused.clean_runs, 0);
  EXPECT_DOUBLE_EQ(refused.merit(), 0.0);
}

}  // namespace
