// `skillsynth swap-bench`'s parts that run no simulation: the options made
// into the conditions and suite to play (the shipped sub-1 s tape's own
// swap-improve line read), the refusals, and the report built from scores.

#include "swap_bench_report.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/recording.hpp"
#include "skillsynth/host/traj/prepare_recording.hpp"
#include "swap_bench_plan.hpp"
#include "test_dirs.hpp"

namespace {

namespace host = skillsynth::host;
namespace physics = skillsynth::host::physics;
using skillsynth::cli::SwapBenchOptions;
using skillsynth::cli::SwapBenchPlan;

const std::string kSub1sTape =
    std::string(skillsynth::test::sourceDir()) + "/config/tapes/swap_placed_sub1s.csv";

// The message planSwapBench refuses O with, or "" when it plans.
template <typename Error>
std::string refusal(const SwapBenchOptions& o, const host::Recording& tape = {}) {
  try {
    (void)skillsynth::cli::planSwapBench(o, tape);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(SwapBenchPlan, ImprovedPlaysTheTapesOwnLineWithoutKicksAfterKicksOff) {
  SwapBenchOptions o;
  o.tape = kSub1sTape;
  o.improved = true;
  o.nominal = true;
  const host::Recording tape = host::readRecording(kSub1sTape);
  const SwapBenchPlan plan = skillsynth::cli::planSwapBench(o, tape);
  ASSERT_EQ(plan.conditions.size(), 1u);
  const physics::TapeCondition& c = plan.conditions.front();
  EXPECT_EQ(c.name, "speedup_8.08672_no_kicks");
  EXPECT_FALSE(c.prepare.kicks);
  EXPECT_DOUBLE_EQ(c.prepare.speedup, 8.0867158942232589);
  EXPECT_DOUBLE_EQ(c.prepare.sigma2_s2, 0.16853870973393617);
  EXPECT_DOUBLE_EQ(c.prepare.kernels_per_s, 8.1751641799123522);
  EXPECT_DOUBLE_EQ(c.prepare.loop_blend_s, 0.097654752270895845);
  EXPECT_DOUBLE_EQ(c.prepare.kick_threshold_rad, 4.5 * host::traj::kRadPerDeg);
  ASSERT_TRUE(plan.improved.has_value());
  EXPECT_FALSE(plan.lead_in.active());
  EXPECT_EQ(plan.suite.size(), 1u);  // nominal
  EXPECT_EQ(plan.seeds, 1);

  // The kick ablation adds the tape with its kicks, listed first; an
  // explicit option wins over the tape's line.
  o.ablate_kicks = true;
  o.sigma2_s2 = 0.2;
  o.nominal = false;
  o.seeds = 3;
  const SwapBenchPlan ablated = skillsynth::cli::planSwapBench(o, tape);
  ASSERT_EQ(ablated.conditions.size(), 2u);
  EXPECT_EQ(ablated.conditions[0].name, "speedup_8.08672");
  EXPECT_TRUE(ablated.conditions[0].prepare.kicks);
  EXPECT_EQ(ablated.conditions[1].name, "speedup_8.08672_no_kicks");
  for (const physics::TapeCondition& a : ablated.conditions) {
    EXPECT_DOUBLE_EQ(a.prepare.sigma2_s2, 0.2);
    EXPECT_DOUBLE_EQ(a.prepare.loop_blend_s, 0.097654752270895845);
  }
  EXPECT_EQ(ablated.suite.size(), 14u);
  EXPECT_EQ(ablated.seeds, 3);
}

TEST(SwapBenchPlan, ASpeedUpOrTheWholeStudyAndOnlyTheNamedPerturbations) {
  SwapBenchOptions o;
  o.tape = "tape.csv";
  o.speedup = 2.5;
  o.kick_threshold_deg = 1.0;
  o.only = {"ball_large_metal"};
  const SwapBenchPlan plan = skillsynth::cli::planSwapBench(o, {});
  ASSERT_EQ(plan.conditions.size(), 1u);
  EXPECT_EQ(plan.conditions[0].name, "speedup_2.5");
  EXPECT_TRUE(plan.conditions[0].prepare.kicks);
  EXPECT_DOUBLE_EQ(plan.conditions[0].prepare.kick_threshold_rad, host::traj::kRadPerDeg);
  EXPECT_DOUBLE_EQ(plan.conditions[0].prepare.sigma2_s2, host::traj::PrepareOptions{}.sigma2_s2);
  ASSERT_EQ(plan.suite.size(), 1u);
  EXPECT_EQ(plan.suite[0].name, "ball_large_metal");
  EXPECT_FALSE(plan.improved.has_value());

  o.speedup = 0.0;
  o.only.clear();
  o.alphas = {1.5, 2.0};
  const SwapBenchPlan study = skillsynth::cli::planSwapBench(o, {});
  EXPECT_EQ(study.conditions.size(), physics::studyConditions({1.5, 2.0}).size());
  EXPECT_EQ(study.conditions.back().name, "speedup_2");
}

TEST(SwapBenchPlan, RefusesWhatItCannotPlayNamingTheOption) {
  SwapBenchOptions o;
  o.tape = "tape.csv";
  o.improved = true;
  EXPECT_EQ(refusal<host::InputError>(o),
            "tape.csv: no '# swap-improve:' line, so no preparation for --improved "
            "(swap-improve writes it into the tapes it improves)");
  o.improved = false;
  o.ablate_kicks = true;
  EXPECT_EQ(refusal<std::invalid_argument>(o), "--ablate-kicks needs --speedup or --improved");
  o.ablate_kicks = false;
  o.lead_in_s = 1.0;
  o.lead_in_from = 0.0;
  EXPECT_EQ(refusal<std::invalid_argument>(o),
            "--lead-in-s / --lead-in-from: lead-in from rate: 0.000000 is not in (0, 1]");
  o.lead_in_from = 0.5;
  o.speedup = 2.5;
  o.only = {"nosuch"};
  EXPECT_EQ(refusal<std::invalid_argument>(o),
            "--only: no perturbation 'nosuch' in the suite of 14");
  o.nominal = true;
  EXPECT_EQ(refusal<std::invalid_argument>(o),
            "--only picks perturbations of the suite; --nominal has none");
}

TEST(SwapBenchReport, AConditionsRunsStreaksAndWindows) {
  physics::ConditionScore c;
  c.condition = "speedup_2";
  c.swaps = 5;
  c.clean_runs = 1;
  physics::RunScore r;
  r.perturbation = "nominal";
  r.seed = 1;
  r.run.fault = "none";
  r.count.swaps = 5;
  // One swap a period (2 s) then a gap of 3 periods: a streak of 4.
  for (const double t : {1.0, 3.0, 5.0, 7.0, 13.0}) {
    r.count.events.push_back({t, static_cast<int>(r.count.events.size()) + 1});
  }
  c.runs = {r};
  const nlohmann::json j = skillsynth::cli::conditionJson(c, 2.0, 30.0);
  EXPECT_EQ(j.at("runs"), 1);
  EXPECT_DOUBLE_EQ(j.at("clean_fraction").get<double>(), 1.0);
  EXPECT_EQ(j.at("longest_streak_swaps"), 4);
  EXPECT_EQ(j.at("busiest_window_swaps"), 5);
  EXPECT_EQ(j.at("swaps_first_60s_min"), 5);
  const nlohmann::json& run = j.at("per_run").at(0);
  EXPECT_DOUBLE_EQ(run.at("longest_streak").at("max_gap_s").get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(run.at("longest_streak").at("end_s").get<double>(), 7.0);
  EXPECT_DOUBLE_EQ(run.at("first_swap_t_s").get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(run.at("last_swap_t_s").get<double>(), 13.0);
  EXPECT_TRUE(run.at("drop_t_s").is_null());
  EXPECT_TRUE(run.at("clean").get<bool>());
}

TEST(SwapBenchReport, TotalsAndTheSweepsPointsByAlpha) {
  skillsynth::cli::BenchTotals totals;
  physics::ConditionScore a;
  a.swaps = 12;
  a.drops = 1;
  a.simulated_s = 120.0;
  a.wall_s = 4.0;
  a.cpu_s = 3.0;
  totals.add(a);
  totals.add(a);
  nlohmann::json out;
  totals.writeTo(out);
  EXPECT_EQ(out.at("swaps"), 24);
  EXPECT_EQ(out.at("drops"), 2);
  EXPECT_DOUBLE_EQ(out.at("real_time_factor").get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(out.at("cpu_real_time_factor").get<double>(), 40.0);

  const nlohmann::json conditions = nlohmann::json::array(
      {{{"condition", "raw_loop"}, {"runs", 4}, {"swaps_per_minute", 3.0}, {"clean_runs", 0}},
       {{"condition", "speedup_2.5"}, {"runs", 4}, {"swaps_per_minute", 20.0}, {"clean_runs", 1}},
       {{"condition", "smooth_kicks"}, {"runs", 4}, {"swaps_per_minute", 8.0}, {"clean_runs", 4}},
       {{"condition", "speedup_2.5_no_kicks"},
        {"runs", 4},
        {"swaps_per_minute", 1.0},
        {"clean_runs", 0}},
       {{"condition", "speedup_1.5"}, {"runs", 0}, {"swaps_per_minute", 0.0}, {"clean_runs", 0}}});
  const std::vector<physics::SpeedupPoint> points =
      skillsynth::cli::speedupPoints(conditions, {1.5, 2.5});
  ASSERT_EQ(points.size(), 3u);
  EXPECT_DOUBLE_EQ(points[0].alpha, 1.0);  // smooth_kicks stands for alpha 1
  EXPECT_DOUBLE_EQ(points[0].clean_fraction, 1.0);
  EXPECT_DOUBLE_EQ(points[1].alpha, 1.5);
  EXPECT_DOUBLE_EQ(points[1].clean_fraction, 0.0);  // no runs
  EXPECT_DOUBLE_EQ(points[2].alpha, 2.5);
  EXPECT_DOUBLE_EQ(points[2].swaps_per_minute, 20.0);
  EXPECT_DOUBLE_EQ(points[2].clean_fraction, 0.25);
  // A sweep with its own alpha 1 leaves smooth_kicks out.
  EXPECT_EQ(skillsynth::cli::speedupPoints(conditions, {1.0, 2.5}).size(), 2u);
}

}  // namespace
