// DTW against the published examples of dtaidistance (README, distance_matrix)
// and tslearn (metrics.dtw docstring), and the Sakoe-Chiba band.

#include "skillsynth/host/learn/dtw.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace skillsynth::host::learn {
namespace {

Eigen::MatrixXd series(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

TEST(Dtw, DtaidistanceReadmeExamples) {
  const auto s1 = series({0, 0, 1, 2, 1, 0, 1, 0, 0});
  const auto s2 = series({0, 1, 2, 0, 0, 0, 0, 0, 0});
  const auto s3 = series({0, 0, 1, 2, 1, 0, 0, 0, 0});
  const auto s4 = series({0, 0, 1, 2, 1, 0, 1, 0, 1});
  EXPECT_NEAR(dynamicTimeWarping(s1, s2).distance, 1.41421356, 1e-8);
  EXPECT_NEAR(dynamicTimeWarping(s1, s3).distance, 1.0, 1e-12);
  EXPECT_NEAR(dynamicTimeWarping(s2, s3).distance, 1.0, 1e-12);
  EXPECT_NEAR(dynamicTimeWarping(s1, s4).distance, 1.0, 1e-12);
  EXPECT_NEAR(dynamicTimeWarping(s2, s4).distance, 1.73205081, 1e-8);
  EXPECT_NEAR(dynamicTimeWarping(s3, s4).distance, 1.41421356, 1e-8);
  // Unequal lengths (distance_matrix_fast example): 11 and 8 samples.
  const auto u2 = series({0, 1, 2, 0, 0, 0, 0, 0, 0, 0, 0});
  const auto u3 = series({0, 0, 1, 2, 1, 0, 0, 0});
  EXPECT_NEAR(dynamicTimeWarping(s1, u2).distance, 1.41421356, 1e-8);
  EXPECT_NEAR(dynamicTimeWarping(s1, u3).distance, 1.0, 1e-12);
  EXPECT_NEAR(dynamicTimeWarping(u2, u3).distance, 1.0, 1e-12);
}

TEST(Dtw, TslearnDocstringExamples) {
  EXPECT_DOUBLE_EQ(dynamicTimeWarping(series({1, 2, 3}), series({1, 2, 2, 3})).distance, 0.0);
  EXPECT_DOUBLE_EQ(dynamicTimeWarping(series({1, 2, 3}), series({1, 2, 2, 3, 4})).distance, 1.0);
}

TEST(Dtw, MultivariateUsesEuclideanSampleDistance) {
  Eigen::MatrixXd a(3, 2);
  a << 0, 0, 1, 1, 2, 2;
  Eigen::MatrixXd b(3, 2);
  b << 0, 0, 1, 1, 2, 5;  // last sample 3 away
  const auto r = dynamicTimeWarping(a, b, {.window = -1, .want_path = true});
  EXPECT_NEAR(r.distance, 3.0, 1e-12);
  EXPECT_NEAR(r.average_distance, 1.0, 1e-12);  // 3 / max(3, 3)
  ASSERT_EQ(r.path.size(), 3U);
  EXPECT_EQ(r.path.front(), std::make_pair(0, 0));
  EXPECT_EQ(r.path.back(), std::make_pair(2, 2));
}

TEST(Dtw, BandOfZeroIsTheEuclideanDistanceAndWideBandIsUnconstrained) {
  const auto s1 = series({0, 0, 1, 2, 1, 0, 1, 0, 0});
  const auto s2 = series({0, 1, 2, 0, 0, 0, 0, 0, 0});
  EXPECT_NEAR(dynamicTimeWarping(s1, s2, {.window = 0}).distance, (s1 - s2).norm(), 1e-12);
  // s2 is s1's bump shifted by one: a band of 1 suffices for the optimum.
  EXPECT_NEAR(dynamicTimeWarping(s1, s2, {.window = 1}).distance, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(dynamicTimeWarping(s1, s2, {.window = 100}).distance, std::sqrt(2.0), 1e-12);
  // A band on unequal lengths still reaches the corner.
  const auto r = dynamicTimeWarping(series({1, 2, 3}), series({1, 2, 2, 3, 4}), {.window = 0});
  EXPECT_TRUE(std::isfinite(r.distance));
  EXPECT_NEAR(r.average_distance, r.distance / 5.0, 1e-15);
}

TEST(Dtw, PathIsMonotoneAndEndsInTheCorners) {
  const auto s1 = series({0, 0, 1, 2, 1, 0, 1, 0, 0, 2, 1, 0, 0});
  const auto s2 = series({0, 1, 2, 3, 1, 0, 0, 0, 2, 1, 0, 0, 0});
  const auto r = dynamicTimeWarping(s1, s2, {.window = -1, .want_path = true});
  ASSERT_FALSE(r.path.empty());
  EXPECT_EQ(r.path.front(), std::make_pair(0, 0));
  EXPECT_EQ(r.path.back(), std::make_pair(12, 12));
  double sum = 0.0;
  for (std::size_t k = 0; k < r.path.size(); ++k) {
    const auto [i, j] = r.path[k];
    sum += (s1(i) - s2(j)) * (s1(i) - s2(j));
    if (k > 0) {
      const int di = i - r.path[k - 1].first;
      const int dj = j - r.path[k - 1].second;
      EXPECT_TRUE(di >= 0 && dj >= 0 && di <= 1 && dj <= 1 && di + dj >= 1);
    }
  }
  EXPECT_NEAR(std::sqrt(sum), r.distance, 1e-12);
}

TEST(Dtw, RejectsEmptyAndMismatchedSeries) {
  EXPECT_THROW((void)dynamicTimeWarping(Eigen::MatrixXd(0, 1), series({1})), std::invalid_argument);
  EXPECT_THROW((void)dynamicTimeWarping(Eigen::MatrixXd::Zero(2, 2), series({1, 2})),
               std::invalid_argument);
}

}  // namespace
}  // namespace skillsynth::host::learn
