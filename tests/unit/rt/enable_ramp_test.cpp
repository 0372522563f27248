#include "skillsynth/rt/enable_ramp.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace skillsynth::rt {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(EnableRampTest, SmoothstepAtItsEndsAndMiddle) {
  EnableRamp ramp(0.5);
  ramp.start(100 * kMs);
  EXPECT_TRUE(ramp.started());
  EXPECT_EQ(ramp.at(100 * kMs).s, 0.0);
  EXPECT_EQ(ramp.at(100 * kMs).ds_dt_per_s, 0.0);
  EXPECT_DOUBLE_EQ(ramp.at(350 * kMs).s, 0.5);
  EXPECT_DOUBLE_EQ(ramp.at(350 * kMs).ds_dt_per_s, 3.0);  // 1.5 / 0.5 s, the maximum
  EXPECT_DOUBLE_EQ(ramp.at(225 * kMs).s, 0.15625);        // u = 1/4: 3/16 - 2/64
  EXPECT_EQ(ramp.at(600 * kMs).s, 1.0);
  EXPECT_EQ(ramp.at(600 * kMs).ds_dt_per_s, 0.0);
  EXPECT_EQ(ramp.at(5000 * kMs).s, 1.0);
  ramp.stop();
  EXPECT_FALSE(ramp.started());
}

TEST(EnableRampTest, NoRampMeansAtOnce) {
  EnableRamp ramp(0.0);
  ramp.start(0);
  EXPECT_EQ(ramp.at(0).s, 1.0);
}

TEST(EnableRampTest, BlendStartsAtRestAndEndsOnTheTarget) {
  const JointReference target{1.2, 0.4, 0.3};
  const JointReference at_start = EnableRamp::blend({0.0, 0.0}, 0.2, target);
  EXPECT_EQ(at_start.position_rad, 0.2);
  EXPECT_EQ(at_start.velocity_rad_s, 0.0);
  EXPECT_EQ(at_start.feedforward_a, 0.0);
  const JointReference mid = EnableRamp::blend({0.5, 3.0}, 0.2, target);
  EXPECT_DOUBLE_EQ(mid.position_rad, 0.7);
  EXPECT_DOUBLE_EQ(mid.velocity_rad_s, 0.5 * 0.4 + 3.0 * 1.0);
  EXPECT_DOUBLE_EQ(mid.feedforward_a, 0.15);
  const JointReference done = EnableRamp::blend({}, 0.2, target);
  EXPECT_EQ(done.position_rad, 1.2);
  EXPECT_EQ(done.velocity_rad_s, 0.4);
  EXPECT_EQ(done.feedforward_a, 0.3);
}

TEST(EnableRampTest, PerCycleStepNeverExceedsTheSlopeBound) {
  EnableRamp ramp(0.5);
  ramp.start(0);
  const double distance = 1.0;
  const double bound = 1.5 * 0.002 / 0.5 * distance;
  double previous = 0.0;
  double largest = 0.0;
  for (std::int64_t t = 0; t <= 600 * kMs; t += 2 * kMs) {
    const double r = EnableRamp::blend(ramp.at(t), 0.0, {distance, 0.0, 0.0}).position_rad;
    largest = std::fmax(largest, std::fabs(r - previous));
    ASSERT_LE(std::fabs(r - previous), bound + 1e-15) << t;
    previous = r;
  }
  EXPECT_GT(largest, 0.99 * bound);  // the bound is tight, so it tests something
  EXPECT_EQ(previous, distance);
}

}  // namespace
}  // namespace skillsynth::rt
