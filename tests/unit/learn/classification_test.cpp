// 1-NN labelling (issue 14): segment features, the nearest neighbour, and the
// repeated stratified evaluation on data whose answer is known.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/learn/nearest_neighbour.hpp"
#include "skillsynth/host/learn/segment_features.hpp"
#include "test_dirs.hpp"

namespace skillsynth::host::learn {
namespace {

std::string sourceFile(const std::string& relative) {
  return std::string(skillsynth::test::sourceDir()) + "/" + relative;
}

LabelledExample example(const std::string& label, double x, double y) {
  LabelledExample e;
  e.label = label;
  e.features = Eigen::Vector2d(x, y);
  return e;
}

TEST(SegmentFeatures, ALineStaysALineAtAnyLength) {
  // Rows 2..12 of p_i = (i, 2 i, -i) resampled to 6 rows: i = 2, 4, ..., 12.
  Eigen::MatrixXd track(15, 3);
  for (int i = 0; i < 15; ++i) {
    track.row(i) << i, 2.0 * i, -i;
  }
  const Eigen::VectorXd f = resampleSegment(track, 2, 12, 6);
  ASSERT_EQ(f.size(), 18);
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(f(3 * k), 2.0 + 2.0 * k, 1e-12);
    EXPECT_NEAR(f(3 * k + 1), 4.0 + 4.0 * k, 1e-12);
    EXPECT_NEAR(f(3 * k + 2), -2.0 - 2.0 * k, 1e-12);
  }
  // Between samples: rows 0..3 to 3 rows gives i = 0, 1.5, 3.
  EXPECT_NEAR(resampleSegment(track, 0, 3, 3)(3), 1.5, 1e-12);
}

TEST(NearestNeighbour, TheClosestExampleAndTheFirstOfEquals) {
  const std::vector<LabelledExample> train = {example("a", 0, 0), example("b", 3, 4),
                                              example("c", 3, 4)};
  const auto m = nearestNeighbour(train, Eigen::Vector2d(2.9, 4.0));
  EXPECT_EQ(m.index, 1U);
  EXPECT_NEAR(m.distance, 0.1, 1e-12);
  EXPECT_EQ(nearestNeighbour(train, Eigen::Vector2d(0.1, -0.1)).index, 0U);
}

TEST(CrossValidation, SeparatedClassesAreAlwaysRightAndRowsStopWhereClassesRunOut) {
  // Three clusters far apart, 6, 6 and 4 examples.
  std::vector<LabelledExample> ex;
  for (int i = 0; i < 6; ++i) {
    ex.push_back(example("left", -10.0 + 0.1 * i, 0.0));
    ex.push_back(example("right", 10.0 + 0.1 * i, 0.0));
  }
  for (int i = 0; i < 4; ++i) {
    ex.push_back(example("up", 0.0, 10.0 + 0.1 * i));
  }
  CrossValidationOptions o;
  o.repetitions = 20;
  o.max_k = 7;
  const auto rows = crossValidateNearestNeighbour(ex, o);
  ASSERT_EQ(rows.size(), 7U);
  for (int k = 1; k <= 3; ++k) {
    EXPECT_EQ(rows[k - 1].classes, 3) << k;
    EXPECT_EQ(rows[k - 1].tested_per_repetition, 16 - 3 * k) << k;
    EXPECT_DOUBLE_EQ(rows[k - 1].mean_accuracy, 1.0) << k;
  }
  // k = 4..5: "up" has no example left to test, two classes remain.
  EXPECT_EQ(rows[3].classes, 2);
  EXPECT_EQ(rows[3].tested_per_repetition, 4);
  EXPECT_EQ(rows[5].classes, 0);  // k = 6: no class keeps a test example
  EXPECT_EQ(rows[6].classes, 0);
}

TEST(CrossValidation, OverlappingClassesAreConfusedAndTheSeedFixesTheSplits) {
  // "a" and "b" drawn from the same points: 1-NN can only guess between them.
  std::vector<LabelledExample> ex;
  for (int i = 0; i < 8; ++i) {
    ex.push_back(example("a", 0.3 * i, 0.0));
    ex.push_back(example("b", 0.3 * i + 0.05, 0.0));
    ex.push_back(example("far", 50.0 + i, 0.0));
  }
  CrossValidationOptions o;
  o.repetitions = 200;
  o.max_k = 2;
  o.seed = 5;
  const auto rows = crossValidateNearestNeighbour(ex, o);
  // "far" is always right (1/3 of the tests); a and b are a coin toss.
  EXPECT_GT(rows[0].mean_accuracy, 0.45);
  EXPECT_LT(rows[0].mean_accuracy, 0.85);
  EXPECT_GT(rows[0].std_accuracy, 0.0);
  const auto again = crossValidateNearestNeighbour(ex, o);
  EXPECT_DOUBLE_EQ(again[1].mean_accuracy, rows[1].mean_accuracy);
  o.seed = 6;
  EXPECT_NE(crossValidateNearestNeighbour(ex, o)[1].mean_accuracy, rows[1].mean_accuracy);
}

TEST(LabelledExamples, TheShippedRunGivesItsMovementsInTheBodyFrame) {
  const std::string run = sourceFile("tests/data/pick_and_place_mocap/subject1_run1.tsv");
  SegmentFeatureOptions o;
  const auto whole = loadLabelledExamples({run}, o);
  ASSERT_EQ(whole.size(), 6U);  // 10 labelled segments, 4 of them `_part`
  EXPECT_EQ(whole[0].label, "approach_forward");
  EXPECT_EQ(whole[0].first_frame, 690);
  EXPECT_EQ(whole[0].features.size(), 3 * kDefaultFeatureSamples);
  EXPECT_EQ(loadLabelledExamples({run}, o, true).size(), 10U);
  // In the body frame the hand stays within arm's reach of the back (< 1.2 m).
  for (const auto& e : whole) {
    for (int k = 0; k < kDefaultFeatureSamples; ++k) {
      EXPECT_LT(e.features.segment<3>(3 * k).norm(), 1.2) << e.label;
    }
  }
  // The same segment of the same run is its own nearest neighbour.
  EXPECT_EQ(nearestNeighbour(whole, whole[3].features).index, 3U);
  EXPECT_THROW((void)loadLabelledExamples({sourceFile("tests/data")}, o), InputError);
}

}  // namespace
}  // namespace skillsynth::host::learn
