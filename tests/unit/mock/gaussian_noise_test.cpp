// The A/D noise source is a standard normal: moments and tail mass, including
// the ziggurat's base-strip tail beyond r = 3.44.
#include "skillsynth/hal/mock/gaussian_noise.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace skillsynth::hal::mock {
namespace {

TEST(GaussianNoise, MomentsAndTailsAreThoseOfAStandardNormal) {
  GaussianNoise noise(12345);
  constexpr int kSamples = 2'000'000;
  double sum = 0.0;
  double sum_sq = 0.0;
  double sum_4 = 0.0;
  int beyond_2 = 0;
  int beyond_3_5 = 0;
  for (int k = 0; k < kSamples; ++k) {
    const double x = noise.nextStandard();
    sum += x;
    sum_sq += x * x;
    sum_4 += x * x * x * x;
    beyond_2 += std::abs(x) > 2.0 ? 1 : 0;
    beyond_3_5 += std::abs(x) > 3.5 ? 1 : 0;
  }
  const double n = kSamples;
  const double p2 = beyond_2 / n;
  const double p35 = beyond_3_5 / n;
  std::printf("mean %.2e var %.5f kurtosis %.4f P(|x|>2) %.5f P(|x|>3.5) %.3e\n", sum / n,
              sum_sq / n, sum_4 / n, p2, p35);
  // Bounds are ~5 standard errors of each estimate at this sample size.
  EXPECT_NEAR(sum / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(sum_sq / n, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(sum_4 / n, 3.0, 5.0 * std::sqrt(96.0 / n));
  EXPECT_NEAR(p2, 0.0455003, 5.0 * std::sqrt(0.0455 / n));     // 2 (1 - Phi(2))
  EXPECT_NEAR(p35, 4.65258e-4, 5.0 * std::sqrt(4.65e-4 / n));  // 2 (1 - Phi(3.5))
}

TEST(GaussianNoise, SameSeedSameStreamZeroSigmaDrawsNothing) {
  GaussianNoise a(9);
  GaussianNoise b(9);
  GaussianNoise c(10);
  bool differs = false;
  for (int k = 0; k < 1000; ++k) {
    const double x = a.next(0.5);
    ASSERT_EQ(x, b.next(0.5));
    differs = differs || x != c.next(0.5);
    EXPECT_EQ(a.next(0.0), 0.0);  // and does not advance a ...
  }
  EXPECT_TRUE(differs);
  EXPECT_EQ(a.next(1.0), b.next(1.0));  // ... so a and b are still in step
}

}  // namespace
}  // namespace skillsynth::hal::mock
