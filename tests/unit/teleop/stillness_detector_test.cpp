// The calibration session's stillness criterion: a full window of complete
// frames within the spread bound is still, a moving or short window is not,
// occluded frames are left out and a long occlusion empties the window, and
// the mean is the hold's average.

#include "skillsynth/host/teleop/stillness_detector.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

namespace skillsynth::host::teleop {
namespace {

using Frame = std::vector<std::optional<Eigen::Vector3d>>;

Frame two(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return {a, b};
}

TEST(StillnessDetector, AFullWindowWithinTheSpreadIsStillAndItsMeanIsTheHold) {
  StillnessDetector d(2, {.window_frames = 10, .spread_mm = 2.0, .max_gap_frames = 3});
  // Alternating +-1 mm in x about (100, 0, 0) and (0, 50, 0): spread 1 mm.
  for (int i = 0; i < 9; ++i) {
    const double dx = i % 2 == 0 ? 1.0 : -1.0;
    EXPECT_FALSE(d.add(two({100.0 + dx, 0, 0}, {dx, 50.0, 0}))) << "frame " << i;
  }
  EXPECT_EQ(d.frames(), 9U);
  EXPECT_TRUE(d.add(two({99.0, 0, 0}, {-1.0, 50.0, 0})));  // 10th frame
  EXPECT_NEAR(d.spreadMm(), 1.0, 1e-12);
  const auto m = d.mean();
  ASSERT_EQ(m.size(), 2U);
  EXPECT_NEAR((m[0] - Eigen::Vector3d(100, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((m[1] - Eigen::Vector3d(0, 50, 0)).norm(), 0.0, 1e-12);
}

TEST(StillnessDetector, OneFingertipMovingMoreThanTheBoundIsNotStill) {
  StillnessDetector d(2, {.window_frames = 10, .spread_mm = 2.0, .max_gap_frames = 3});
  // The second point moves 0.5 mm per frame: 4.5 mm over the window, so
  // 2.25 mm from the mean at both ends.
  for (int i = 0; i < 10; ++i) {
    d.add(two({100, 0, 0}, {0.5 * i, 50, 0}));
  }
  EXPECT_EQ(d.frames(), 10U);
  EXPECT_FALSE(d.still());
  EXPECT_NEAR(d.spreadMm(), 2.25, 1e-12);
  // It stops: once the window holds only the stopped frames it is still.
  for (int i = 0; i < 9; ++i) {
    EXPECT_FALSE(d.add(two({100, 0, 0}, {10, 50, 0}))) << i;
  }
  // Window: 4.5 once, then 10 nine times: mean 9.45, spread 4.95.
  EXPECT_FALSE(d.still());
  EXPECT_TRUE(d.add(two({100, 0, 0}, {10, 50, 0})));
  EXPECT_NEAR(d.mean()[1].x(), 10.0, 1e-12);
}

TEST(StillnessDetector, OccludedFramesStayOutAndALongOcclusionEmptiesTheWindow) {
  StillnessDetector d(2, {.window_frames = 5, .spread_mm = 2.0, .max_gap_frames = 3});
  for (int i = 0; i < 4; ++i) {
    d.add(two({1, 2, 3}, {4, 5, 6}));
  }
  // Three frames with the second tip occluded: left out, window kept.
  for (int i = 0; i < 3; ++i) {
    EXPECT_FALSE(d.add({Eigen::Vector3d(1, 2, 3), std::nullopt}));
    EXPECT_EQ(d.frames(), 4U);
    EXPECT_EQ(d.gap(), static_cast<std::size_t>(i + 1));
  }
  EXPECT_TRUE(d.add(two({1, 2, 3}, {4, 5, 6})));
  EXPECT_EQ(d.gap(), 0U);
  // Four in a row (more than max_gap_frames): the window starts again.
  for (int i = 0; i < 4; ++i) {
    d.add({std::nullopt, Eigen::Vector3d(4, 5, 6)});
  }
  EXPECT_EQ(d.frames(), 0U);
  EXPECT_FALSE(d.still());
  EXPECT_TRUE(d.mean().empty());
  EXPECT_EQ(d.spreadMm(), 0.0);
  // A frame of the wrong size counts as incomplete.
  d.add(two({1, 2, 3}, {4, 5, 6}));
  d.add({Eigen::Vector3d(1, 2, 3)});
  EXPECT_EQ(d.frames(), 1U);
}

TEST(StillnessDetector, NoisyHoldAtHalfTheBoundIsStillAndTheMeanIsWithinTheNoise) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.3);
  StillnessDetector d(1, {.window_frames = 30, .spread_mm = 3.0, .max_gap_frames = 10});
  const Eigen::Vector3d p(120.0, -30.0, 15.0);
  for (int i = 0; i < 30; ++i) {
    d.add({Eigen::Vector3d(p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)))});
  }
  EXPECT_TRUE(d.still()) << d.spreadMm();
  EXPECT_GT(d.spreadMm(), 0.3);
  EXPECT_LT((d.mean()[0] - p).norm(), 0.3);  // 0.3 / sqrt(30) per axis
  d.reset();
  EXPECT_EQ(d.frames(), 0U);
}

TEST(StillnessDetector, RefusesNoPointsOrAOneFrameWindow) {
  EXPECT_THROW(StillnessDetector(0, {}), std::invalid_argument);
  EXPECT_THROW(StillnessDetector(2, {.window_frames = 1}), std::invalid_argument);
}

}  // namespace
}  // namespace skillsynth::host::teleop
