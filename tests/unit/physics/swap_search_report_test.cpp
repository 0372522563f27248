// `skillsynth swap-search`'s parts that search nothing: the options made into
// searchSwapTape's family, start, suite and weights, the refusals, the report
// and a checkpoint tape's comment.

#include "swap_search_report.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/physics/wave_gait.hpp"
#include "swap_search_plan.hpp"
#include "test_dirs.hpp"

namespace {

namespace physics = skillsynth::host::physics;
using skillsynth::cli::SwapSearchCliOptions;

const std::string kSub1sTape =
    std::string(skillsynth::test::sourceDir()) + "/config/tapes/swap_placed_sub1s.csv";

TEST(SwapSearchPlan, TheFamilyItsStartAndTheSuite) {
  SwapSearchCliOptions o;
  physics::SwapSearchOptions p = skillsynth::cli::planSwapSearch(o);
  EXPECT_FALSE(p.wave_family);
  EXPECT_EQ(p.x0.size(), 0);  // the tray gait, the search's own start
  EXPECT_EQ(p.suite.size(), 14u);
  EXPECT_EQ(p.per_evaluation, 4);
  EXPECT_EQ(p.budget, 600);

  o.start = "wave";
  o.suite = 0;
  o.weights = {"nominal=3"};
  p = skillsynth::cli::planSwapSearch(o);
  EXPECT_EQ(p.x0, physics::waveKeyframes(physics::waveStart()));
  EXPECT_EQ(p.suite.size(), 1u);  // nominal only, one run a candidate
  EXPECT_EQ(p.per_evaluation, 1);
  EXPECT_DOUBLE_EQ(p.weights.at("nominal"), 3.0);

  o.start = "tray";
  o.from = kSub1sTape;
  p = skillsynth::cli::planSwapSearch(o);
  EXPECT_EQ(p.from, kSub1sTape);
  EXPECT_DOUBLE_EQ(p.x0[0], 0.057834885289377233);  // the tape's swap-search params
  EXPECT_DOUBLE_EQ(p.x0[p.x0.size() - 1], 0.86553390200533553);
}

TEST(SwapSearchPlan, RefusesWhatItCannotSearch) {
  SwapSearchCliOptions o;
  o.from = kSub1sTape;
  o.family = "wave";
  try {
    (void)skillsynth::cli::planSwapSearch(o);
    FAIL() << "--from with --family wave";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "--from starts the keyframe search; --family wave starts at the family's own "
                 "start");
  }
  o.family = "keyframes";
  o.from = "nosuch.csv";
  EXPECT_THROW((void)skillsynth::cli::planSwapSearch(o), skillsynth::host::InputError);
  o.from.clear();
  o.weights = {"nosuch=1"};
  EXPECT_THROW((void)skillsynth::cli::planSwapSearch(o), skillsynth::host::InputError);
}

TEST(SwapSearchReport, PlayedSecondsTheVerdictAndTheCheckpointComment) {
  SwapSearchCliOptions o;
  o.output = "found.csv";
  o.speedup = 2.5;
  o.periods = 2.0;
  o.validate_periods = 4.0;
  EXPECT_DOUBLE_EQ(skillsynth::cli::playedPeriodS(o), 3.0);
  physics::SwapSearchResult r;
  r.best.runs = 15;
  r.best.clean_runs = 2;
  r.best.min_swaps = 0;
  const physics::SwapSearchOptions p = skillsynth::cli::planSwapSearch(o);
  nlohmann::json j = skillsynth::cli::searchReportJson(o, p, r);
  EXPECT_DOUBLE_EQ(j.at("evaluated_s").get<double>(), 6.0);
  EXPECT_DOUBLE_EQ(j.at("validated_s").get<double>(), 12.0);
  EXPECT_FALSE(j.at("found").get<bool>());  // a clean run that never swapped
  r.best.min_swaps = 1;
  EXPECT_TRUE(skillsynth::cli::searchFound(r));
  o.speedup = 0.0;
  EXPECT_DOUBLE_EQ(skillsynth::cli::playedPeriodS(o), 7.5);

  physics::SwapSearchProgress progress;
  progress.generation = 3;
  progress.evaluations = 48;
  progress.validation.clean_runs = 2;
  progress.validation.runs = 3;
  progress.validation.swaps = 7;
  EXPECT_EQ(skillsynth::cli::checkpointComment(progress),
            "checkpoint: the best validated point after generation 3 (48 evaluations): 2/3 "
            "clean, 7 swaps");
}

}  // namespace
