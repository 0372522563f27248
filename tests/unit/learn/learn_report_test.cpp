// `skillsynth learn`'s parts that need no data: --free and --robots read, and
// the per-robot tally made into report.json's figures and the summary lines.

#include "learn_report.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "learn_options.hpp"
#include "learn_transfer.hpp"
#include "skillsynth/host/input_error.hpp"

namespace {

using skillsynth::cli::FreeMapParameters;
using skillsynth::cli::LearnResults;
using skillsynth::cli::RobotTally;
using skillsynth::cli::TransferOutcome;

TEST(LearnOptions, FreeParametersAreReadFromTheListAndAnUnknownOneIsNamed) {
  const FreeMapParameters os = skillsynth::cli::parseFreeMapParameters("offset,scale");
  EXPECT_TRUE(os.offset);
  EXPECT_FALSE(os.rotation);
  EXPECT_TRUE(os.scale);
  const FreeMapParameters r = skillsynth::cli::parseFreeMapParameters(",rotation,");
  EXPECT_FALSE(r.offset);
  EXPECT_TRUE(r.rotation);
  EXPECT_FALSE(r.scale);
  // Nothing named: nothing free (not the embodiment's default offset).
  EXPECT_FALSE(skillsynth::cli::parseFreeMapParameters("").offset);
  try {
    (void)skillsynth::cli::parseFreeMapParameters("offset,Scale,shear");
    FAIL() << "an unknown parameter was taken";
  } catch (const skillsynth::host::InputError& e) {
    EXPECT_STREQ(e.what(), "--free: unknown parameter 'Scale' (offset, rotation, scale)");
  }
  EXPECT_EQ(skillsynth::cli::splitCommas("ur5,,ur10,"), (std::vector<std::string>{"ur5", "ur10"}));
  EXPECT_TRUE(skillsynth::cli::splitCommas(",").empty());
}

TransferOutcome mapped(double mapping_s, double cpu_ms) {
  TransferOutcome o;
  o.embodied = true;
  o.mapping_s = mapping_s;
  o.mapping_cpu_ms = cpu_ms;
  return o;
}

/// Five segments on one robot: too short, two transferred, one too fast
/// only, one too fast and out of reach.
RobotTally fiveSegments() {
  RobotTally t;
  t.robot = "ur5";
  TransferOutcome short_one;
  short_one.failure_kinds = {"too short"};
  t.add(short_one);
  TransferOutcome a = mapped(0.010, 5.0);
  a.transferred = true;
  a.average_dtw_m = 0.002;
  a.average_dtw_mapping_m = 0.001;
  a.path = skillsynth::host::learn::WorkspacePath{};
  t.add(a);
  TransferOutcome b = mapped(0.030, 7.0);
  b.transferred = true;
  b.average_dtw_m = 0.004;
  b.average_dtw_mapping_m = 0.003;
  t.add(b);
  TransferOutcome fast = mapped(0.020, 9.0);
  fast.failure_kinds = {"velocity"};
  fast.time_scale_needed = 1.4;
  t.add(fast);
  TransferOutcome far = mapped(0.040, 11.0);
  far.failure_kinds = {"velocity", "reach"};
  t.add(far);
  return t;
}

TEST(LearnReport, ATallyCountsEachSegmentOnceAndItsMappingsTimes) {
  const RobotTally t = fiveSegments();
  EXPECT_EQ(t.total, 5);
  EXPECT_EQ(t.transferred, 2);
  EXPECT_EQ(t.paths.size(), 1U);  // only the outcome that kept one
  const nlohmann::json j = skillsynth::cli::robotReportJson(t);
  EXPECT_EQ(j["transferred"], 2);
  EXPECT_EQ(j["total"], 5);
  EXPECT_EQ(j["failure_reasons"],
            nlohmann::json::parse(R"({"too short":1,"velocity":2,"reach":1})"));
  EXPECT_NEAR(j["mean_average_dtw_m"].get<double>(), 0.003, 1e-15);
  EXPECT_NEAR(j["mean_average_dtw_mapping_m"].get<double>(), 0.002, 1e-15);
  // The four mapped segments (the short one was never mapped): 10 20 30 40 ms.
  EXPECT_NEAR(j["mapping_s_total"].get<double>(), 0.1, 1e-15);
  EXPECT_NEAR(j["mapping_ms_median"].get<double>(), 25.0, 1e-12);
  EXPECT_NEAR(j["mapping_ms_mean"].get<double>(), 25.0, 1e-12);
  EXPECT_NEAR(j["mapping_ms_max"].get<double>(), 40.0, 1e-12);
  EXPECT_DOUBLE_EQ(j["mapping_cpu_ms_median"].get<double>(), 8.0);
  EXPECT_DOUBLE_EQ(j["mapping_cpu_ms_mean"].get<double>(), 8.0);
  EXPECT_EQ(j["velocity_only_failures"]["count"], 1);
  EXPECT_DOUBLE_EQ(j["velocity_only_failures"]["time_scale_needed_median"].get<double>(), 1.4);
  EXPECT_EQ(j["velocity_only_failures"]["within_time_scale_1_5"], 1);
}

TEST(LearnReport, ARobotNothingReachedHasNoDtwAndZeroTimes) {
  RobotTally t;
  TransferOutcome short_one;
  short_one.failure_kinds = {"too short"};
  t.add(short_one);
  const nlohmann::json j = skillsynth::cli::robotReportJson(t);
  EXPECT_TRUE(j["mean_average_dtw_m"].is_null());
  EXPECT_TRUE(j["mean_average_dtw_mapping_m"].is_null());
  EXPECT_EQ(j["mapping_ms_median"], 0.0);
  EXPECT_EQ(j["mapping_ms_mean"], 0.0);
  EXPECT_EQ(j["mapping_ms_max"], 0.0);
  EXPECT_EQ(j["mapping_cpu_ms_mean"], 0.0);
  EXPECT_EQ(j["velocity_only_failures"]["count"], 0);
}

TEST(LearnReport, ASegmentsRowSaysWhatItsTransferGave) {
  skillsynth::cli::LearnSegment seg;
  seg.run = "run1";
  seg.index = 3;
  seg.label = "approach";
  TransferOutcome too_short;
  too_short.failures = {"too short: fewer than 4 samples"};
  EXPECT_EQ(skillsynth::cli::perSegmentRow(seg, "ur5", too_short), nlohmann::json::parse(R"(
      {"run": "run1", "segment": 3, "label": "approach", "robot": "ur5", "ok": false,
       "failures": ["too short: fewer than 4 samples"]})"));
  TransferOutcome ok = mapped(0.012, 6.5);
  ok.transferred = true;
  ok.offset_m = {0.5, -0.25, 0.125};
  ok.average_dtw_m = 0.002;
  ok.average_dtw_mapping_m = 0.001;
  EXPECT_EQ(skillsynth::cli::perSegmentRow(seg, "ur10", ok), nlohmann::json::parse(R"(
      {"run": "run1", "segment": 3, "label": "approach", "robot": "ur10", "ok": true,
       "failures": [], "mapping_cpu_ms": 6.5, "mapping_ms": 12.0,
       "offset_m": [0.5, -0.25, 0.125], "average_dtw_m": 0.002,
       "average_dtw_mapping_m": 0.001})"));
  TransferOutcome fast = mapped(0.5, 1.0);
  fast.failures = {"velocity: elbow reaches 3.2 rad/s"};
  fast.time_scale_needed = 1.02;
  const nlohmann::json row = skillsynth::cli::perSegmentRow(seg, "ur5", fast);
  EXPECT_EQ(row["time_scale_needed"], 1.02);
  EXPECT_FALSE(row.contains("average_dtw_m"));
  EXPECT_EQ(row["failures"][0], "velocity: elbow reaches 3.2 rad/s");
}

TEST(LearnReport, MedianOfOddEvenAndNone) {
  EXPECT_EQ(skillsynth::cli::medianOf({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(skillsynth::cli::medianOf({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_EQ(skillsynth::cli::medianOf({}), 0.0);
}

TEST(LearnReport, TheSummaryLinesAndTheExitVerdict) {
  LearnResults r;
  r.segments = 5;
  r.robots.push_back(fiveSegments());
  r.transferred_to_all = 2;
  EXPECT_FALSE(r.allTransferred());
  std::ostringstream out;
  skillsynth::cli::printLearnSummary(out, r, "OUT/report.json");
  EXPECT_EQ(out.str(),
            "learn: 5 segments, report in OUT/report.json; transferred to all 1 robots: 2\n"
            "  ur5      transferred 2 / 5, mean average DTW 3.00 mm, mapping 25.0 ms median "
            "(CPU 8.0 ms, 0.1 s wall in all)\n"
            "    reach: 1 segments\n"
            "    too short: 1 segments\n"
            "    velocity: 2 segments\n"
            "    velocity alone: 1 segments, 1.40 times slower would do (median)\n");
  RobotTally all;
  TransferOutcome ok = mapped(0.01, 1.0);
  ok.transferred = true;
  all.add(ok);
  r.robots = {all};
  EXPECT_TRUE(r.allTransferred());
}

TEST(LearnReport, TheReportCarriesTheOptionsAndEveryRobot) {
  skillsynth::cli::LearnCliOptions o;
  o.dir = "demos";
  o.seed = 7;
  o.free = "offset,scale";
  LearnResults r;
  r.segments = 5;
  r.robots.push_back(fiveSegments());
  r.per_segment.push_back({{"run", "run1"}});
  r.transferred_to_all = 2;
  const nlohmann::json j = skillsynth::cli::learnReportJson(o, r, {"OUT/ur5_workspace.png"});
  EXPECT_EQ(j["directory"], "demos");
  EXPECT_EQ(j["segmentation"], "manual");
  EXPECT_EQ(j["segments"], 5);
  EXPECT_EQ(j["cma_seed"], 7);
  EXPECT_EQ(j["free_parameters"], "offset,scale");
  EXPECT_EQ(j["transferred_to_all_robots"], 2);
  EXPECT_EQ(j["plots"], nlohmann::json::parse(R"(["OUT/ur5_workspace.png"])"));
  EXPECT_EQ(j["robots"]["ur5"], skillsynth::cli::robotReportJson(r.robots[0]));
  EXPECT_EQ(j["per_segment"].size(), 1U);
}

}  // namespace
