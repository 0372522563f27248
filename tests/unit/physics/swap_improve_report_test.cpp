// `skillsynth swap-improve`'s parts that search nothing: the options made
// into improveSkill's start, box, suites and curriculum (on the shipped
// sub-1 s tape's keyframes, at its own line's values), the refusals, and the
// report built from a result.

#include "swap_improve_report.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/physics/ball_placement.hpp"
#include "skillsynth/host/physics/keyframe_tape.hpp"
#include "skillsynth/host/recording.hpp"
#include "swap_improve_plan.hpp"
#include "test_dirs.hpp"

namespace {

namespace host = skillsynth::host;
namespace physics = skillsynth::host::physics;
using skillsynth::cli::SwapImproveCliOptions;

const std::string kRobot = std::string(skillsynth::test::sourceDir()) + "/config/gifu_hand.yaml";
const std::string kSub1sTape =
    std::string(skillsynth::test::sourceDir()) + "/config/tapes/swap_placed_sub1s.csv";

class SwapImprovePlan : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = physics::loadBenchModel(kRobot);
    keyframes_ = physics::keyframeParams(host::readRecording(kSub1sTape), kSub1sTape);
    // The tape's own '# swap-improve:' line.
    o_.tape = kSub1sTape;
    o_.start_alpha = 8.0867158942232589;
    o_.sigma2_s2 = 0.16853870973393617;
    o_.kernels_per_s = 8.1751641799123522;
    o_.loop_blend_s = 0.097654752270895845;
    o_.no_kicks = true;
    o_.start_protocol = "placed";
    o_.suite = 2;
  }
  // The message planSwapImprove refuses o_ with, or "" when it plans.
  std::string refusal() const {
    try {
      (void)skillsynth::cli::planSwapImprove(o_, keyframes_, model_.robot);
    } catch (const std::invalid_argument& e) {
      return e.what();
    } catch (const skillsynth::host::InputError& e) {
      return std::string("InputError: ") + e.what();
    }
    return "";
  }
  physics::BenchModel model_;
  Eigen::VectorXd keyframes_;
  SwapImproveCliOptions o_;
};

TEST_F(SwapImprovePlan, StartsAtTheGivenPointInsideTheBoxOnBothSuites) {
  o_.weights = {"nominal=2"};
  o_.budget = 40;
  o_.holdout_seeds = 3;
  const physics::SwapImproveOptions p =
      skillsynth::cli::planSwapImprove(o_, keyframes_, model_.robot);
  const physics::ImproveParams start = physics::decodeImprove(p.search.x0);
  EXPECT_DOUBLE_EQ(start.alpha, 8.0867158942232589);
  EXPECT_DOUBLE_EQ(start.sigma2_s2, 0.16853870973393617);
  EXPECT_DOUBLE_EQ(start.kernels_per_s, 8.1751641799123522);
  EXPECT_DOUBLE_EQ(start.loop_blend_s, 0.097654752270895845);
  EXPECT_FALSE(start.free_keyframes);
  ASSERT_EQ(p.search.lower.size(), p.search.x0.size());
  ASSERT_EQ(p.search.upper.size(), p.search.x0.size());
  for (Eigen::Index i = 0; i < p.search.x0.size(); ++i) {
    EXPECT_LE(p.search.lower[i], p.search.x0[i]) << i;
    EXPECT_GE(p.search.upper[i], p.search.x0[i]) << i;
  }
  EXPECT_EQ(p.search.suite.size(), 2u);
  EXPECT_EQ(p.holdout.size(), 2u);
  EXPECT_NE(p.search.suite[0].name, "");
  EXPECT_DOUBLE_EQ(p.search.weights.at("nominal"), 2.0);
  EXPECT_EQ(p.search.run_base.start, physics::StartProtocol::kPlaced);
  EXPECT_FALSE(p.kicks);
  EXPECT_EQ(p.search.budget, 40);
  EXPECT_EQ(p.holdout_seeds, 3);
  EXPECT_DOUBLE_EQ(p.max_alpha, 12.0);

  // --free-keyframes: the gait's timing and angles searched too.
  o_.free_keyframes = true;
  const physics::SwapImproveOptions free =
      skillsynth::cli::planSwapImprove(o_, keyframes_, model_.robot);
  EXPECT_EQ(free.search.x0.size(), physics::ImproveLayout::kDimensionWithKeyframes);
  EXPECT_EQ(free.search.lower.size(), physics::ImproveLayout::kDimensionWithKeyframes);
}

TEST_F(SwapImprovePlan, RefusesASpeedUpOutsideTheBoxAndBadOptions) {
  o_.max_alpha = 6.0;
  EXPECT_EQ(refusal(), "--alpha 8.08672 is above --max-alpha 6");
  o_.max_alpha = 12.0;
  o_.stages = {9.0, 5.0};
  EXPECT_EQ(refusal(), "--stages: 5 is not above --alpha 8.08672 and at most --max-alpha 12");
  o_.stages = {13.0};
  EXPECT_EQ(refusal(), "--stages: 13 is not above --alpha 8.08672 and at most --max-alpha 12");
  o_.stages = {9.0, 12.0};
  EXPECT_EQ(refusal(), "");
  o_.weights = {"nosuch=2"};
  EXPECT_EQ(refusal(),
            "InputError: --weight 'nosuch=2': 'nosuch' is not the nominal condition nor a "
            "perturbation of the "
            "suite");
  o_.weights.clear();
  o_.lead_in.seconds = 1.0;
  o_.lead_in.from_rate = 0.0;
  EXPECT_EQ(refusal(), "lead-in from rate: 0.000000 is not in (0, 1]");
}

TEST(SwapImproveReport, TheKeptPointItsPaceAndTheHeldOutVerdict) {
  SwapImproveCliOptions o;
  o.tape = "in.csv";
  o.output = "out.csv";
  o.period_s = 7.5;
  physics::SwapImproveResult r;
  r.best.alpha = 5.0;
  r.best.kick_amplitude_rad = Eigen::VectorXd::Constant(physics::kKicks, 0.05);
  r.best.kick_instant = Eigen::VectorXd::Constant(physics::kKicks, 0.25);
  r.holdout.runs = 30;
  r.holdout.clean_runs = 30;
  r.holdout.swaps_per_minute = 40.0;
  r.stages.push_back({6.0, 6.5, 4, 5, 30.0, true});
  const nlohmann::json j = skillsynth::cli::improveReportJson(o, {{"nominal", 2.0}}, r);
  EXPECT_DOUBLE_EQ(j.at("tape_period_s").get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(j.at("holdout").at("swap_period_s").get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(j.at("training").at("swap_period_s").get<double>(), 0.0);  // no swaps
  EXPECT_TRUE(j.at("holdout_clean").get<bool>());
  EXPECT_EQ(j.at("kicks").size(), static_cast<std::size_t>(physics::kKicks));
  EXPECT_DOUBLE_EQ(j.at("kicks").at(0).at("instant").get<double>(), 0.25);
  ASSERT_EQ(j.at("stages").size(), 1u);
  EXPECT_DOUBLE_EQ(j.at("stages").at(0).at("tape_period_s").get<double>(), 1.25);
  EXPECT_DOUBLE_EQ(j.at("weights").at("nominal").get<double>(), 2.0);
  EXPECT_TRUE(j.at("lead_in").is_null());
  r.holdout.clean_runs = 29;
  EXPECT_FALSE(skillsynth::cli::holdoutClean(r));
  r.holdout = {};
  EXPECT_FALSE(skillsynth::cli::holdoutClean(r));  // no judgement, no verdict
}

}  // namespace
