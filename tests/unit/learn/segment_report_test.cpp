// `skillsynth segment`'s parts that need no recording: the options checked
// and handed to the learn library, the borders scored against the manual
// ones, and what is printed and written of it.

#include "segment_report.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "segment_options.hpp"
#include "skillsynth/host/input_error.hpp"

namespace {

namespace learn = skillsynth::host::learn;
using skillsynth::cli::SegmentCliOptions;
using skillsynth::cli::SegmentScore;
using skillsynth::cli::SegmentTotals;

TEST(SegmentOptions, MinusOAndPlotTakeOneFileAndTheMethodIsRead) {
  SegmentCliOptions o;
  o.files = {"a.tsv", "b.tsv"};
  EXPECT_NO_THROW(skillsynth::cli::checkSegmentOutputs(o));  // printing only: any count
  o.plot = "seg.png";
  try {
    skillsynth::cli::checkSegmentOutputs(o);
    FAIL() << "--plot was taken with two files";
  } catch (const skillsynth::host::InputError& e) {
    EXPECT_STREQ(e.what(), "-o and --plot take one FILE.tsv (got 2)");
  }
  o.files = {"a.tsv"};
  EXPECT_NO_THROW(skillsynth::cli::checkSegmentOutputs(o));

  o.method = "kmeans";
  EXPECT_THROW((void)skillsynth::cli::segmentationOptions(o), skillsynth::host::InputError);
  o.method = "minima";
  o.fraction = 0.25;
  o.min_duration_s = 0.5;
  const learn::SegmentationOptions minima = skillsynth::cli::segmentationOptions(o);
  EXPECT_EQ(minima.method, learn::SegmentationMethod::kSpeedMinima);
  EXPECT_EQ(minima.minima.fraction_of_peak, 0.25);
  EXPECT_EQ(minima.minima.min_duration_s, 0.5);
  EXPECT_FALSE(minima.vmci.progress);  // the baseline is instant: no bar
  o.method = "vmci";
  o.seed = 7;
  const learn::SegmentationOptions vmci = skillsynth::cli::segmentationOptions(o);
  EXPECT_EQ(vmci.vmci.seed, 7U);
  EXPECT_TRUE(vmci.vmci.progress);
  o.quiet = true;
  EXPECT_FALSE(skillsynth::cli::segmentationOptions(o).vmci.progress);

  o.marker = "Hand side";
  o.step = 2;
  o.max_gap = 4;
  const learn::DemonstrationOptions d = skillsynth::cli::demonstrationOptions(o);
  EXPECT_EQ(d.marker, "Hand side");
  EXPECT_EQ(d.step, 2);
  EXPECT_EQ(d.max_gap_samples, 4);
}

TEST(SegmentReport, TheInteriorScoreLeavesTheSharedEndsOut) {
  // Borders 0 10 20 30 against manual 0 11 25 30 within 2 samples: 0, 10~11
  // and 30 match; inside, only 10~11 of 10 20 against 11 25.
  const SegmentScore s = skillsynth::cli::scoreSegmentation({0, 10, 20, 30}, {0, 11, 25, 30}, 2);
  EXPECT_EQ(s.all.detected, 4);
  EXPECT_EQ(s.all.reference, 4);
  EXPECT_EQ(s.all.matched, 3);
  EXPECT_EQ(s.interior.detected, 2);
  EXPECT_EQ(s.interior.reference, 2);
  EXPECT_EQ(s.interior.matched, 1);
  // Two borders are only the ends: nothing inside.
  const SegmentScore ends = skillsynth::cli::scoreSegmentation({0, 30}, {0, 11, 30}, 2);
  EXPECT_EQ(ends.interior.detected, 0);
  EXPECT_EQ(ends.interior.reference, 1);

  SegmentTotals totals;
  totals.score += s;
  totals.score += ends;
  EXPECT_EQ(totals.score.all.detected, 6);
  EXPECT_EQ(totals.score.all.matched, 5);
  EXPECT_EQ(totals.score.interior.reference, 3);

  const nlohmann::json j = skillsynth::cli::segmentScoreJson(s, 2);
  EXPECT_EQ(j["tolerance_samples"], 2);
  EXPECT_EQ(j["all"]["manual"], 4);
  EXPECT_EQ(j["all"]["precision"].get<double>(), 0.75);
  EXPECT_EQ(j["interior"]["recall"].get<double>(), 0.5);
}

learn::Segmentation threeBorders() {
  learn::Segmentation seg;
  seg.change_samples = {0, 13, 48};
  seg.change_frames = {690, 729, 834};
  seg.vmci.most_particles = 120;
  seg.vmci.filter_runs = 3;
  seg.seconds = 0.25;
  return seg;
}

TEST(SegmentReport, AFileIsWrittenWithItsSegmentsInFrameNumbers) {
  learn::Demonstration demo;
  demo.t_s = {11.5, 11.55, 11.6};
  demo.position_m = Eigen::MatrixXd::Zero(3, 3);
  SegmentCliOptions o;
  o.seed = 4;
  const nlohmann::json j = skillsynth::cli::segmentationJson(
      "run.tsv", o, learn::SegmentationMethod::kVmci, demo, threeBorders());
  EXPECT_EQ(j["source"], "run.tsv");
  EXPECT_EQ(j["marker"], "Hand top");
  EXPECT_EQ(j["method"], "vmci");
  EXPECT_EQ(j["step"], 3);
  EXPECT_NEAR(j["rate_hz"].get<double>(), 20.0, 1e-9);
  EXPECT_EQ(j["samples"], 3);
  EXPECT_EQ(j["change_point_samples"], nlohmann::json::parse("[0, 13, 48]"));
  EXPECT_EQ(j["segments"], nlohmann::json::parse(R"([{"start index": 690, "end index": 729},
                                                     {"start index": 729, "end index": 834}])"));
  EXPECT_EQ(j["vmci"],
            nlohmann::json::parse(R"({"seed": 4, "most_particles": 120, "filter_runs": 3})"));
  EXPECT_FALSE(j.contains("minima"));
  o.fraction = 0.1;
  const nlohmann::json m = skillsynth::cli::segmentationJson(
      "run.tsv", o, learn::SegmentationMethod::kSpeedMinima, demo, threeBorders());
  EXPECT_EQ(m["method"], "minima");
  EXPECT_EQ(m["minima"]["fraction_of_peak"].get<double>(), 0.1);
  EXPECT_FALSE(m.contains("vmci"));

  // --json: one file's object as it is, several under "runs" with the totals.
  const nlohmann::json one = nlohmann::json::array({j});
  SegmentTotals totals;
  totals.seconds = 0.5;
  EXPECT_EQ(skillsynth::cli::segmentRunsJson(one, totals, true, 3), j);
  const nlohmann::json two = nlohmann::json::array({j, m});
  const nlohmann::json both = skillsynth::cli::segmentRunsJson(two, totals, false, 3);
  EXPECT_EQ(both["runs"], two);
  EXPECT_EQ(both["seconds"].get<double>(), 0.5);
  EXPECT_FALSE(both.contains("score"));
  EXPECT_EQ(skillsynth::cli::segmentRunsJson(two, totals, true, 3)["score"]["tolerance_samples"],
            3);
}

TEST(SegmentReport, TheLinesOfTextNameTheBordersAndTheScores) {
  std::ostringstream plain;
  skillsynth::cli::printSegmentation(plain, "run.tsv", learn::SegmentationMethod::kVmci,
                                     threeBorders(), nullptr, 3);
  EXPECT_EQ(plain.str(), "run.tsv: vmci, 2 segments, borders at frames 690 729 834 (0.250 s)\n");
  const SegmentScore s = skillsynth::cli::scoreSegmentation({0, 10, 20, 30}, {0, 11, 25, 30}, 2);
  std::ostringstream scored;
  skillsynth::cli::printSegmentation(scored, "run.tsv", learn::SegmentationMethod::kSpeedMinima,
                                     threeBorders(), &s, 2);
  EXPECT_EQ(scored.str(),
            "run.tsv: minima, 2 segments, borders at frames 690 729 834 (0.250 s)\n"
            "  vs manual within 2 samples: precision 0.75 recall 0.75 (interior 0.50 0.50)\n");

  SegmentTotals totals;
  totals.seconds = 1.5;
  totals.score = s;
  std::ostringstream time_only;
  skillsynth::cli::printSegmentTotals(time_only, 2, totals, false);
  EXPECT_EQ(time_only.str(), "2 files, 1.500 s\n");
  std::ostringstream with_score;
  skillsynth::cli::printSegmentTotals(with_score, 2, totals, true);
  EXPECT_EQ(with_score.str(),
            "2 files, 1.500 s; all borders: precision 0.750 recall 0.750; interior: precision "
            "0.500 recall 0.500\n");
}

}  // namespace
