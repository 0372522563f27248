#include "skillsynth/host/grid_resampler.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace skillsynth::host {
namespace {

// 500 Hz arrivals with lost samples kept at 30 Hz: the exact grid k / 30, the
// values interpolated (a ramp comes out exact). The old "next_t = t + 1/rate"
// rule kept the first arrival at or after each next_t: 29.4 Hz.
TEST(GridResampler, ExactGridFromJitteryArrivals) {
  GridResampler grid(30.0);
  for (int c = 0; c <= 1000; ++c) {
    if (c % 37 == 5) {
      continue;  // a lost state sample
    }
    const double t = c * 0.002;
    grid.add(t, {2.0 * t, -t});
  }
  ASSERT_EQ(grid.times().size(), 61U);  // 0 .. 2 s
  for (std::size_t k = 0; k < grid.times().size(); ++k) {
    EXPECT_EQ(grid.times()[k], static_cast<double>(k) / 30.0);
    EXPECT_NEAR(grid.rows()[k][0], 2.0 * grid.times()[k], 1e-12);
    EXPECT_NEAR(grid.rows()[k][1], -grid.times()[k], 1e-12);
  }
  const double span = grid.times().back() - grid.times().front();
  EXPECT_DOUBLE_EQ(static_cast<double>(grid.times().size() - 1) / span, 30.0);
}

TEST(GridResampler, WithoutARateEverySamplePasses) {
  GridResampler grid(0.0);
  grid.add(0.0, {1.0});
  grid.add(0.002, {2.0});
  grid.add(0.002, {3.0});  // repeated time: ignored
  grid.add(0.006, {4.0});
  ASSERT_EQ(grid.times().size(), 3U);
  EXPECT_EQ(grid.rows()[2][0], 4.0);
}

}  // namespace
}  // namespace skillsynth::host
