#include "skillsynth/host/grid_resampler.hpp"

#include <gtest/gtest.h>

#include <algorithm>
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

// A setpoint stream at 30 Hz seen in 500 Hz state samples: each grid sample
// holds the setpoint in force, so a step comes out whole on one sample
// wherever the grid falls between the two cycles around it. Interpolated, the
// same arrivals split it.
TEST(GridResampler, HeldStepsStayWhole) {
  const auto setpoint = [](double t) { return t >= 0.1 ? 8.0 : 0.0; };  // the kick
  for (const double offset_s : {0.0, 0.0005, 0.001, 0.0015}) {
    GridResampler held(30.0, GridResampler::Between::kHold);
    GridResampler lerp(30.0);
    for (int c = 0; c <= 100; ++c) {
      const double t = offset_s + c * 0.002;
      held.add(t, {setpoint(t)});
      lerp.add(t, {setpoint(t)});
    }
    ASSERT_EQ(held.times().size(), lerp.times().size());
    double largest_held = 0.0;
    double largest_lerp = 0.0;
    for (std::size_t k = 1; k < held.rows().size(); ++k) {
      largest_held = std::max(largest_held, held.rows()[k][0] - held.rows()[k - 1][0]);
      largest_lerp = std::max(largest_lerp, lerp.rows()[k][0] - lerp.rows()[k - 1][0]);
      // Each held sample is a value the stream had at or before t_k.
      EXPECT_TRUE(held.rows()[k][0] == 0.0 || held.rows()[k][0] == 8.0);
    }
    EXPECT_EQ(largest_held, 8.0) << "offset " << offset_s;
    // Grid time 3/30 = 0.1 s lies between two cycles unless a cycle lands on it.
    if (offset_s != 0.0) {
      EXPECT_LT(largest_lerp, 8.0) << "offset " << offset_s;
    }
  }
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
