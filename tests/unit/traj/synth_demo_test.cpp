#include "skillsynth/host/traj/synth_demo.hpp"

#include <gtest/gtest.h>

#include "skillsynth/host/traj/idle_crop.hpp"
#include "skillsynth/host/traj/kicks.hpp"
#include "skillsynth/host/traj/prepare.hpp"
#include "skillsynth/host/traj/uniform_rate.hpp"

namespace skillsynth::host::traj {
namespace {

TEST(SynthDemo, GifuColumnsRateAndLength) {
  const SyntheticSwap s = synthesizeBallSwap(1);
  const Recording& r = s.recording;
  ASSERT_EQ(r.columns.size(), 16U);
  EXPECT_EQ(r.columns[0], "thumb_j1_deg");
  EXPECT_EQ(r.columns[3], "thumb_j4_deg");
  EXPECT_EQ(r.columns[4], "index_abd_deg");
  EXPECT_EQ(r.columns[5], "index_prox_deg");
  EXPECT_EQ(r.columns[6], "index_mid_deg");
  EXPECT_EQ(r.columns[15], "little_mid_deg");
  EXPECT_EQ(r.sampleCount(), 256U);  // 7.5 s swap + 1 s idle at 30 Hz, both ends included
  EXPECT_DOUBLE_EQ(r.t_s.back(), 255.0 / 30.0);
  EXPECT_FALSE(checkUniformRate(r.t_s).first_irregular.has_value());
  EXPECT_NEAR(checkUniformRate(r.t_s).rate_hz, 30.0, 1e-9);
  EXPECT_EQ(s.idle_start_sample, 225);
  ASSERT_FALSE(r.comments.empty());
  EXPECT_EQ(r.comments[0].rfind("SYNTHETIC", 0), 0U);
}

TEST(SynthDemo, ExactlyThreeKicksWherePlanted) {
  for (const std::uint64_t seed : {1U, 2U, 42U, 12345U}) {
    const SyntheticSwap s = synthesizeBallSwap(seed);
    const auto kicks =
        detectKicks(valuesRad(s.recording), KickDetection{4.5 * kRadPerDeg, 30.0, 30.0});
    ASSERT_EQ(kicks.size(), 3U) << seed;
    ASSERT_EQ(s.planted_kicks.size(), 3U);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(kicks[k].joint, s.planted_kicks[k][0]) << seed;
      EXPECT_EQ(kicks[k].sample, s.planted_kicks[k][1]) << seed;
    }
  }
}

TEST(SynthDemo, QuietIdleTailPlausibleRanges) {
  const SyntheticSwap s = synthesizeBallSwap(7);
  const Eigen::MatrixXd& v = s.recording.values;
  const Eigen::Index idle = s.idle_start_sample;
  const Eigen::MatrixXd tail = v.bottomRows(v.rows() - idle);
  EXPECT_LT(maxPerCycleChange(tail).maxCoeff(), 0.1);  // deg, well below the 0.2 threshold
  const Eigen::Index kept = idleCropLength(valuesRad(s.recording), 0.2 * kRadPerDeg, 30.0, 30.0);
  EXPECT_LE(kept, idle + 1);
  EXPECT_GE(kept, idle - 3);
  for (Eigen::Index j = 0; j < 16; ++j) {
    const bool abduction =
        s.recording.columns[static_cast<std::size_t>(j)].find("_abd") != std::string::npos;
    EXPECT_GE(v.col(j).minCoeff(), abduction ? -15.0 : 0.0) << j;
    EXPECT_LE(v.col(j).maxCoeff(), abduction ? 15.0 : 90.0) << j;
    EXPECT_GT(v.col(j).maxCoeff() - v.col(j).minCoeff(), 3.0) << j;  // every joint moves
  }
}

TEST(SynthDemo, SeededAndReproducible) {
  const auto a = synthesizeBallSwap(5).recording;
  const auto b = synthesizeBallSwap(5).recording;
  const auto c = synthesizeBallSwap(6).recording;
  EXPECT_EQ(a.values, b.values);
  EXPECT_GT((a.values - c.values).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_LT((a.values - c.values).cwiseAbs().maxCoeff(), 10.0);  // same swap, other noise
}

}  // namespace
}  // namespace skillsynth::host::traj
