// The swap detector on scripted ball paths (palm frame): what counts as a
// swap, what must not (the cases an optimiser would exploit), and drops.

#include "skillsynth/host/physics/swap_detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

namespace {

namespace physics = skillsynth::host::physics;
constexpr double kPi = std::numbers::pi;

// Balls at +-r about a centre, the joining line at angle phi(t), 100 Hz.
std::vector<physics::BallSample> scripted(double seconds, const std::function<double(double)>& phi,
                                          double r = 0.02) {
  std::vector<physics::BallSample> out;
  for (int i = 0; i <= static_cast<int>(seconds * 100); ++i) {
    const double t = i * 0.01;
    const double a = phi(t);
    physics::BallSample s;
    s.t_s = t;
    s.a = {-r * std::cos(a), 0.03 - r * std::sin(a), 0.0125};
    s.b = {r * std::cos(a), 0.03 + r * std::sin(a), 0.0125};
    out.push_back(s);
  }
  return out;
}

TEST(SwapDetector, SteadyRotationCountsEachHalfTurn) {
  // Three and a bit half-turns in 30 s, counter-clockwise.
  const auto trace = scripted(30.0, [](double t) { return 3.3 * kPi * t / 30.0; });
  const physics::SwapCount c = physics::countSwaps(trace);
  EXPECT_EQ(c.swaps, 3);
  EXPECT_EQ(c.direction, 1);
  EXPECT_EQ(c.reverse_swaps, 0);
  EXPECT_FALSE(c.dropped);
  ASSERT_EQ(c.events.size(), 3U);
  // The first counts once the line is hysteresis past pi: t = (pi + 0.35) / rate.
  EXPECT_NEAR(c.events[0].t_s, (kPi + 0.35) / (3.3 * kPi / 30.0), 0.02);
  EXPECT_NEAR(c.swaps_per_minute, 6.0, 1e-6);
  EXPECT_NEAR(c.mean_period_s, 30.0 / 3.3, 0.05);
}

TEST(SwapDetector, ClockwiseCountsTheSame) {
  const auto trace = scripted(20.0, [](double t) { return -2.2 * kPi * t / 20.0; });
  const physics::SwapCount c = physics::countSwaps(trace);
  EXPECT_EQ(c.swaps, 2);
  EXPECT_EQ(c.direction, -1);
}

TEST(SwapDetector, OscillationAcrossTheLineIsNoSwap) {
  // A ball rocking back and forth: the line swings +-100 deg for a minute.
  const auto trace = scripted(60.0, [](double t) { return 1.75 * std::sin(2.0 * kPi * t / 3.0); });
  const physics::SwapCount c = physics::countSwaps(trace);
  EXPECT_EQ(c.swaps, 0);
  EXPECT_EQ(c.reverse_swaps, 0);
}

TEST(SwapDetector, HalfTurnForthAndBackCountsOnceNotEveryCrossing) {
  // The exploit of a detector that counts crossings: the balls exchange
  // places and exchange back, ten times. A naive count gives 20; the state
  // reached is one swap.
  const auto trace = scripted(
      60.0, [](double t) { return 0.5 * (kPi + 0.6) * (1.0 - std::cos(2.0 * kPi * t / 6.0)); });
  const physics::SwapCount c = physics::countSwaps(trace);
  EXPECT_EQ(c.swaps, 1);
  EXPECT_EQ(c.reverse_swaps, 0);
}

TEST(SwapDetector, FullTurnsSwungBothWaysDoNotAddUp) {
  // Swinging +1.2 turns and -1.2 turns: the main direction counts its two
  // half-turns once, the other way is reported apart and not as swaps.
  const auto trace =
      scripted(60.0, [](double t) { return 2.4 * kPi * std::sin(2.0 * kPi * t / 20.0); });
  const physics::SwapCount c = physics::countSwaps(trace);
  EXPECT_EQ(c.swaps, 2);
  EXPECT_EQ(c.reverse_swaps, 2);
  EXPECT_EQ(c.direction, 1);
}

TEST(SwapDetector, JitterAtTheHalfTurnCountsOnce) {
  // Creep to pi, then dither +-0.3 rad about pi + 0.2 for 20 s.
  const auto trace = scripted(30.0, [](double t) {
    return t < 10.0 ? (kPi + 0.2) * t / 10.0 : kPi + 0.2 + 0.3 * std::sin(40.0 * t);
  });
  const physics::SwapCount c = physics::countSwaps(trace);
  EXPECT_EQ(c.swaps, 1);
  EXPECT_EQ(c.events.size(), 1U);
}

TEST(SwapDetector, BelowTheHysteresisNothingCounts) {
  const auto trace = scripted(10.0, [](double t) { return (kPi + 0.3) * t / 10.0; });
  EXPECT_EQ(physics::countSwaps(trace).swaps, 0);
}

TEST(SwapDetector, BallsStackedGiveNoAngleAndNoSpuriousTurn) {
  // For 2 s one ball sits on the other (same x, y): the line has no
  // direction. A detector that took atan2 of noise there would count turns.
  auto trace = scripted(10.0, [](double t) { return 0.3 * t; });
  for (physics::BallSample& s : trace) {
    if (s.t_s > 4.0 && s.t_s < 6.0) {
      s.b = s.a;
      s.b[0] += 1e-4 * std::sin(977.0 * s.t_s);
      s.b[1] += 1e-4 * std::cos(911.0 * s.t_s);
      s.b[2] += 0.025;
    }
  }
  const physics::SwapCount c = physics::countSwaps(trace);
  EXPECT_EQ(c.swaps, 0);
  EXPECT_NEAR(c.net_turn_rad, 3.0, 0.05);
}

TEST(SwapDetector, DropStopsCountingAtTheDrop) {
  auto trace = scripted(30.0, [](double t) { return 3.3 * kPi * t / 30.0; });
  for (physics::BallSample& s : trace) {
    if (s.t_s >= 12.0) {
      s.b[2] = -0.05 - (s.t_s - 12.0);  // falls off the palm
    }
  }
  const physics::SwapCount c = physics::countSwaps(trace);
  EXPECT_TRUE(c.dropped);
  EXPECT_NEAR(c.drop_t_s, 12.0, 1e-9);
  EXPECT_EQ(c.dropped_ball, 1);
  EXPECT_STREQ(physics::dropSide(c.drop_position_m), "below");
  EXPECT_EQ(c.swaps, 1);  // pi + 0.35 is reached at 10.1 s, 2 pi + 0.35 only at 19.2 s
}

TEST(SwapDetector, DropSideNamesTheWorkspaceFaceLeft) {
  const physics::HandWorkspace w;
  EXPECT_STREQ(physics::dropSide({0.07, 0.0, 0.01}, w), "index");
  EXPECT_STREQ(physics::dropSide({-0.07, 0.0, 0.01}, w), "little");
  EXPECT_STREQ(physics::dropSide({0.0, 0.16, 0.01}, w), "fingertips");
  EXPECT_STREQ(physics::dropSide({0.0, -0.07, 0.01}, w), "wrist");
  EXPECT_STREQ(physics::dropSide({0.0, 0.0, 0.13}, w), "above");
  EXPECT_STREQ(physics::dropSide({0.0, 0.0, 0.01}, w), "inside");
}

TEST(SwapDetector, SettlingBeforeTheTapeIsLeftOut) {
  auto trace =
      scripted(20.0, [](double t) { return t < 5.0 ? 0.0 : 2.2 * kPi * (t - 5.0) / 15.0; });
  for (physics::BallSample& s : trace) {
    s.t_s -= 5.0;
  }
  // A drop before t = 0 (a ball placed outside, during settling) is not the tape's.
  trace.front().a[0] = 0.5;
  EXPECT_EQ(physics::countSwaps(trace, 0.0).swaps, 2);
}

}  // namespace
