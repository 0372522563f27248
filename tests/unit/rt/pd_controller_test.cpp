#include "skillsynth/rt/pd_controller.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace skillsynth::rt {
namespace {

TEST(PdControllerTest, ComputesEachTerm) {
  const PdController pd(PdGains{2.0, 0.1}, 5.0);
  // kp (1.0 - 0.75) + kd (0.5 - 0.25) + 0.2 = 0.5 + 0.025 + 0.2
  EXPECT_DOUBLE_EQ(pd.currentA({1.0, 0.5, 0.2}, 0.75, 0.25), 0.725);
  // Only the proportional term.
  EXPECT_DOUBLE_EQ(pd.currentA({0.3, 0.0, 0.0}, 0.1, 0.0), 0.4);
  // Only damping: moving at 2 rad/s with no velocity reference.
  EXPECT_DOUBLE_EQ(pd.currentA({0.0, 0.0, 0.0}, 0.0, 2.0), -0.2);
  // Only the feed-forward.
  EXPECT_DOUBLE_EQ(pd.currentA({0.0, 0.0, -0.3}, 0.0, 0.0), -0.3);
}

TEST(PdControllerTest, SaturatesBothWays) {
  const PdController pd(PdGains{10.0, 0.0}, 0.6);
  EXPECT_DOUBLE_EQ(pd.currentA({0.05, 0.0, 0.0}, 0.0, 0.0), 0.5);  // inside
  EXPECT_DOUBLE_EQ(pd.currentA({0.1, 0.0, 0.0}, 0.0, 0.0), 0.6);   // 1.0 -> 0.6
  EXPECT_DOUBLE_EQ(pd.currentA({-1.0, 0.0, 0.0}, 0.0, 0.0), -0.6);
  // The feed-forward is inside the saturation too.
  EXPECT_DOUBLE_EQ(pd.currentA({0.0, 0.0, 3.0}, 0.0, 0.0), 0.6);
}

TEST(PdControllerTest, NanNeverReachesTheOutput) {
  const PdController pd(PdGains{1.0, 0.1}, 1.0);
  EXPECT_EQ(pd.currentA({std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0}, 0.0, 0.0), 0.0);
  EXPECT_EQ(PdController::saturate(std::numeric_limits<double>::quiet_NaN(), 1.0), 0.0);
}

TEST(PdControllerTest, KeepsItsGains) {
  const PdController pd(PdGains{3.0, 0.2}, 1.5);
  EXPECT_EQ(pd.gains().kp_a_per_rad, 3.0);
  EXPECT_EQ(pd.gains().kd_a_s_per_rad, 0.2);
  EXPECT_EQ(pd.currentMaxA(), 1.5);
}

}  // namespace
}  // namespace skillsynth::rt
