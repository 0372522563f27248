#include <gtest/gtest.h>

#include <cmath>

#include "skillsynth/host/traj/idle_crop.hpp"
#include "skillsynth/host/traj/kicks.hpp"
#include "skillsynth/host/traj/uniform_rate.hpp"

namespace skillsynth::host::traj {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// 3 joints at 30 Hz: smooth motion (at most ~1 deg per sample) for `moving`
// samples, then `idle` samples with changes of at most 0.15 deg.
Eigen::MatrixXd movingThenIdle(Eigen::Index moving, Eigen::Index idle) {
  Eigen::MatrixXd v(moving + idle, 3);
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    const double t = static_cast<double>(std::min(i, moving - 1)) / 30.0;
    for (Eigen::Index j = 0; j < 3; ++j) {
      v(i, j) = (20.0 + 10.0 * std::sin(1.5 * t + static_cast<double>(j))) * kDeg;
    }
    if (i >= moving) {  // idle: alternating 0.15 deg steps, below the 0.2 deg threshold
      v(i, static_cast<Eigen::Index>(i % 3)) += ((i % 2) == 0 ? 0.15 : 0.0) * kDeg;
    }
  }
  return v;
}

TEST(IdleCrop, RemovesExactlyTheIdleSuffix) {
  Eigen::MatrixXd v = movingThenIdle(100, 40);
  // The last moving sample differs from the one before by more than 0.2 deg
  // on joint 0 (make it certain), so exactly samples 100..139 go.
  v(99, 0) = v(98, 0) + 0.5 * kDeg;
  for (Eigen::Index i = 100; i < 140; ++i) {
    v(i, 0) = v(99, 0) + ((i % 2) == 0 ? 0.15 : 0.0) * kDeg;
  }
  EXPECT_EQ(idleCropLength(v, 0.2 * kDeg, 30.0, 30.0), 100);
  // A change of exactly the threshold is idle ("more than" the threshold moves).
  v(139, 1) = v(138, 1) + 0.25 * kDeg;
  EXPECT_EQ(idleCropLength(v, 0.2 * kDeg, 30.0, 30.0), 140);
  EXPECT_EQ(idleCropLength(v, 0.25 * kDeg + 1e-12, 30.0, 30.0), 100);
}

TEST(IdleCrop, EdgeCases) {
  EXPECT_EQ(idleCropLength(Eigen::MatrixXd(0, 2), 0.01, 30.0, 30.0), 0);
  EXPECT_EQ(idleCropLength(Eigen::MatrixXd::Zero(5, 2), 0.01, 30.0, 30.0),
            1);  // all idle: first sample only
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(5, 2);
  v(4, 1) = 1.0;  // moves at the very end: nothing to crop
  EXPECT_EQ(idleCropLength(v, 0.01, 30.0, 30.0), 5);
  v(4, 1) = 0.0;
  v(1, 0) = 1.0;  // the suffix starting at sample 1 is idle, keep sample 1
  for (Eigen::Index i = 2; i < 5; ++i) {
    v(i, 0) = 1.0;
  }
  EXPECT_EQ(idleCropLength(v, 0.01, 30.0, 30.0), 2);
}

TEST(Kicks, FoundWherePlantedAndNowhereElse) {
  Eigen::MatrixXd v = movingThenIdle(150, 0);
  // Plant: joint 1 up 6 deg at sample 40, joint 0 down 6 deg at 90, joint 2
  // up 4.6 deg at the very last sample, and a 4.4 deg change (below) at 120.
  for (Eigen::Index i = 40; i < 150; ++i) {
    v(i, 1) += 6.0 * kDeg;
  }
  for (Eigen::Index i = 90; i < 150; ++i) {
    v(i, 0) -= 6.0 * kDeg;
  }
  const double lift = 4.4 * kDeg - (v(120, 2) - v(119, 2));  // makes the change at 120 4.4 deg
  for (Eigen::Index i = 120; i < 150; ++i) {
    v(i, 2) += lift;
  }
  v(149, 2) = v(148, 2) + 4.6 * kDeg;
  const auto kicks = detectKicks(v, KickDetection{4.5 * kDeg, 30.0, 30.0});
  ASSERT_EQ(kicks.size(), 3U);
  EXPECT_EQ(kicks[0].joint, 1);
  EXPECT_EQ(kicks[0].sample, 40);
  EXPECT_EQ(kicks[0].before_rad, v(39, 1));
  EXPECT_EQ(kicks[0].at_rad, v(40, 1));
  ASSERT_TRUE(kicks[0].after_rad.has_value());
  EXPECT_EQ(*kicks[0].after_rad, v(41, 1));
  EXPECT_EQ(kicks[1].joint, 0);
  EXPECT_EQ(kicks[1].sample, 90);
  EXPECT_LT(kicks[1].changeRad(), -4.5 * kDeg);
  EXPECT_EQ(kicks[2].joint, 2);
  EXPECT_EQ(kicks[2].sample, 149);
  EXPECT_FALSE(kicks[2].after_rad.has_value());  // no sample 150
  EXPECT_NEAR(kicks[2].changeRad(), 4.6 * kDeg, 1e-12);
}

TEST(Kicks, OrderedBySampleThenJoint) {
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(6, 3);
  v.block(3, 0, 3, 3).setConstant(1.0);  // all three joints kick at sample 3
  v(1, 2) = 1.0;                         // joint 2 kicks at 1 and back at 2
  const auto kicks = detectKicks(v, KickDetection{0.5, 30.0, 30.0});
  ASSERT_EQ(kicks.size(), 5U);
  const std::array<std::array<Eigen::Index, 2>, 5> expect = {
      {{2, 1}, {2, 2}, {0, 3}, {1, 3}, {2, 3}}};
  for (std::size_t k = 0; k < expect.size(); ++k) {
    EXPECT_EQ(kicks[k].joint, expect[k][0]) << k;
    EXPECT_EQ(kicks[k].sample, expect[k][1]) << k;
  }
}

TEST(Kicks, MaxPerCycleChange) {
  Eigen::MatrixXd v(3, 2);
  v << 0.0, 1.0, 0.5, 1.0, 0.25, 4.0;
  const Eigen::VectorXd c = maxPerCycleChange(v);
  EXPECT_EQ(c[0], 0.5);
  EXPECT_EQ(c[1], 3.0);
  const Eigen::VectorXd w = maxPerCycleChange(v, true);
  EXPECT_EQ(w[0], 0.5);  // wrap 0.25 -> 0
  EXPECT_EQ(w[1], 3.0);  // wrap 4 -> 1 is 3 as well
  EXPECT_EQ(maxPerCycleChange(Eigen::MatrixXd::Ones(1, 2)).sum(), 0.0);
}

TEST(UniformRate, AcceptsRoundedStampsRefusesGaps) {
  std::vector<double> t;
  for (int i = 0; i < 100; ++i) {
    t.push_back(std::round(i / 30.0 * 1000.0) / 1000.0);  // printed with 3 decimals
  }
  const RateCheck ok = checkUniformRate(t);
  EXPECT_FALSE(ok.first_irregular.has_value());
  EXPECT_NEAR(ok.rate_hz, 30.0, 1e-9);
  std::vector<double> gap = t;
  gap.erase(gap.begin() + 50);  // a dropped frame: sample 50 is the old 51
  const RateCheck bad = checkUniformRate(gap);
  ASSERT_TRUE(bad.first_irregular.has_value());
  EXPECT_EQ(*bad.first_irregular, 50);
  EXPECT_NEAR(bad.interval_s, 0.067, 1e-12);
  std::vector<double> doubled = t;
  doubled.insert(doubled.begin() + 70, 0.5 * (t[69] + t[70]));  // a doubled frame
  const RateCheck bad2 = checkUniformRate(doubled);
  ASSERT_TRUE(bad2.first_irregular.has_value());
  EXPECT_EQ(*bad2.first_irregular, 70);
  EXPECT_THROW((void)checkUniformRate({0.0}), std::invalid_argument);
}

TEST(UniformRate, ResampleInterpolatesLinearly) {
  const std::vector<double> t = {0.0, 0.1, 0.3, 0.4};
  Eigen::MatrixXd v(4, 1);
  v << 0.0, 1.0, 3.0, 4.0;
  EXPECT_DOUBLE_EQ(medianInterval(t), 0.1);
  std::vector<double> t_out;
  const Eigen::MatrixXd r = resampleUniform(t, v, 0.1, t_out);
  ASSERT_EQ(t_out.size(), 5U);
  EXPECT_NEAR(t_out[4], 0.4, 1e-15);
  for (Eigen::Index k = 0; k < 5; ++k) {
    EXPECT_NEAR(r(k, 0), static_cast<double>(k), 1e-12) << k;
  }
}

}  // namespace
}  // namespace skillsynth::host::traj
