#include "skillsynth/rt/velocity_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace skillsynth::rt {
namespace {

constexpr double kPeriodS = 0.002;
constexpr double kCutoffHz = 50.0;

TEST(VelocityFilterTest, AlphaIsTheExactDiscretisation) {
  const double alpha = VelocityFilter::alphaFor(kCutoffHz, kPeriodS);
  EXPECT_DOUBLE_EQ(alpha, 1.0 - std::exp(-2.0 * std::numbers::pi * 50.0 * 0.002));
  EXPECT_NEAR(alpha, 0.4665119089, 1e-9);
  EXPECT_DOUBLE_EQ(VelocityFilter(kCutoffHz, kPeriodS).alpha(), alpha);
}

TEST(VelocityFilterTest, ResetStartsAtRest) {
  VelocityFilter f(kCutoffHz, kPeriodS);
  f.reset(1.25);
  EXPECT_EQ(f.velocityRadS(), 0.0);
  EXPECT_EQ(f.update(1.25), 0.0);  // no motion, no velocity
}

// A constant velocity V (a position ramp) is a step of the raw difference:
// after k cycles the estimate is exactly V (1 - (1 - alpha)^k).
TEST(VelocityFilterTest, StepResponseOfTheDifferenceIsExact) {
  VelocityFilter f(kCutoffHz, kPeriodS);
  const double alpha = f.alpha();
  const double v_rad_s = 2.0;
  f.reset(0.0);
  for (int k = 1; k <= 60; ++k) {
    const double v = f.update(v_rad_s * kPeriodS * k);
    const double expected = v_rad_s * (1.0 - std::pow(1.0 - alpha, k));
    ASSERT_NEAR(v, expected, 1e-9) << "cycle " << k;
  }
  // One time constant (1 / (2 pi fc) = 3.18 ms) is 1.59 cycles; after 60 it has settled.
  EXPECT_NEAR(f.velocityRadS(), v_rad_s, 1e-12);
}

// A single position step d is an impulse d/T of the difference: it decays
// geometrically, alpha d/T (1 - alpha)^(k-1).
TEST(VelocityFilterTest, PositionStepDecaysGeometrically) {
  VelocityFilter f(kCutoffHz, kPeriodS);
  const double alpha = f.alpha();
  f.reset(0.5);
  const double d_rad = 0.01;
  for (int k = 1; k <= 20; ++k) {
    const double v = f.update(0.5 + d_rad);
    ASSERT_NEAR(v, alpha * d_rad / kPeriodS * std::pow(1.0 - alpha, k - 1), 1e-9) << k;
  }
}

TEST(VelocityFilterTest, DifferenceOverTheElapsedTime) {
  VelocityFilter f(kCutoffHz, kPeriodS);
  f.reset(0.0);
  // 8 mrad over two periods is 2 rad/s, not 4.
  EXPECT_NEAR(f.update(0.008, 2 * kPeriodS), f.alpha() * 2.0, 1e-12);
  EXPECT_NEAR(f.update(0.012, kPeriodS), f.alpha() * 2.0 + f.alpha() * (2.0 - f.alpha() * 2.0),
              1e-12);
}

TEST(VelocityFilterTest, NegativeMotionGivesNegativeVelocity) {
  VelocityFilter f(kCutoffHz, kPeriodS);
  f.reset(0.0);
  const double v = f.update(-0.004);
  EXPECT_NEAR(v, f.alpha() * -2.0, 1e-12);
}

}  // namespace
}  // namespace skillsynth::rt
