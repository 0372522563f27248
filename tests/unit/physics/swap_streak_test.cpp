// Target B's figures (issue 16) on scripted swap times: the longest streak of
// consecutive swaps and the most swaps in any 60 s window, including the
// shape of session 7's 30-minute run (a swap every 3.00 s from 3.74 s: 20 in
// every window after 0.74 s, 19 in the first 60 s).

#include "skillsynth/host/physics/swap_streak.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <vector>

namespace {

namespace physics = skillsynth::host::physics;

std::vector<physics::SwapEvent> every(double first_s, double period_s, int n) {
  std::vector<physics::SwapEvent> out;
  for (int k = 0; k < n; ++k) {
    out.push_back(physics::SwapEvent{first_s + period_s * k, k + 1});
  }
  return out;
}

TEST(SwapStreak, ThirtyMinutesAtThreeSecondsHold20InAWindowButNotTheFirstMinute) {
  const auto events = every(3.74, 3.0, 599);  // last at 1797.74 s
  const physics::SwapWindow w = physics::busiestWindow(events, 60.0, 1800.0);
  EXPECT_EQ(w.swaps, 20);
  EXPECT_DOUBLE_EQ(w.start_s, 3.74);  // the earliest window holding 20
  EXPECT_DOUBLE_EQ(w.window_s, 60.0);
  EXPECT_EQ(physics::swapsBetween(events, 0.0, 60.0), 19);    // the 20th at 60.74 s
  EXPECT_EQ(physics::swapsBetween(events, 0.74, 60.74), 19);  // half-open: 60.74 is out
  EXPECT_EQ(physics::swapsBetween(events, 0.75, 60.75), 20);
  const physics::SwapStreak s = physics::longestStreak(events, 4.5);
  EXPECT_EQ(s.swaps, 599);
  EXPECT_DOUBLE_EQ(s.start_s, 3.74);
  EXPECT_DOUBLE_EQ(s.end_s, 1797.74);
}

TEST(SwapStreak, ASixtySecondRunHasOneWindowTheWholeRun) {
  const auto events = every(3.74, 3.0, 19);
  const physics::SwapWindow w = physics::busiestWindow(events, 60.0, 60.0);
  EXPECT_EQ(w.swaps, 19);
  EXPECT_DOUBLE_EQ(w.start_s, 0.0);
  EXPECT_DOUBLE_EQ(w.window_s, 60.0);
  // Counted from 2.9 s on, the same run holds 20 in its 60 s.
  EXPECT_EQ(physics::busiestWindow(every(2.9, 3.0, 20), 60.0, 60.0).swaps, 20);
}

TEST(SwapStreak, AShorterRunIsItsOwnWindow) {
  const auto events = every(3.0, 3.0, 9);  // 3 .. 27 s
  const physics::SwapWindow w = physics::busiestWindow(events, 60.0, 30.0);
  EXPECT_EQ(w.swaps, 9);
  EXPECT_DOUBLE_EQ(w.window_s, 30.0);
  // A run that dropped at 27 s ends there, the swap at its last sample in.
  EXPECT_EQ(physics::busiestWindow(events, 60.0, 27.0).swaps, 9);
  EXPECT_EQ(physics::busiestWindow({}, 60.0, 30.0).swaps, 0);
}

TEST(SwapStreak, TheWindowMustFitInTheRun) {
  // Dense swaps late in the run: a window starting at them would run past
  // the end, so the last window the run allows [40, 100) is the one.
  std::vector<physics::SwapEvent> events = every(10.0, 10.0, 5);  // 10 .. 50 s
  for (const physics::SwapEvent& e : every(80.0, 1.0, 20)) {      // 80 .. 99 s
    events.push_back(e);
  }
  const physics::SwapWindow w = physics::busiestWindow(events, 60.0, 100.0);
  EXPECT_EQ(w.swaps, 22);  // 40, 50 and the 20 from 80 s
  EXPECT_DOUBLE_EQ(w.start_s, 40.0);
}

TEST(SwapStreak, AGapLongerThanAllowedBreaksTheStreak) {
  // 3, 6, 9, then a stall of 11 s, then 20 .. 32 (5 swaps): the longer one
  // wins; equally long streaks give the earliest.
  std::vector<physics::SwapEvent> events = every(3.0, 3.0, 3);
  for (const physics::SwapEvent& e : every(20.0, 3.0, 5)) {
    events.push_back(e);
  }
  const physics::SwapStreak s = physics::longestStreak(events, 4.5);
  EXPECT_EQ(s.swaps, 5);
  EXPECT_DOUBLE_EQ(s.start_s, 20.0);
  EXPECT_DOUBLE_EQ(s.end_s, 32.0);
  EXPECT_EQ(physics::longestStreak(events, 11.0).swaps, 8);  // the gap allowed
  const physics::SwapStreak tie = physics::longestStreak(every(3.0, 10.0, 3), 4.5);
  EXPECT_EQ(tie.swaps, 1);
  EXPECT_DOUBLE_EQ(tie.start_s, 3.0);
  EXPECT_EQ(physics::longestStreak({}, 4.5).swaps, 0);
}

TEST(SwapStreak, FromTheDetectorOnAScriptedPath) {
  // The line turning pi every 3 s from phase 0: the detector counts half-turn
  // k 0.35 rad past it, at 3 k + 0.33 s; 19 in the first 60 s, 20 in the
  // windows from the first count on.
  std::vector<physics::BallSample> trace;
  for (int i = 0; i <= 12000; ++i) {
    const double t = i * 0.01;
    const double a = std::numbers::pi * t / 3.0;
    physics::BallSample s;
    s.t_s = t;
    s.a = {-0.02 * std::cos(a), 0.03 - 0.02 * std::sin(a), 0.0125};
    s.b = {0.02 * std::cos(a), 0.03 + 0.02 * std::sin(a), 0.0125};
    trace.push_back(s);
  }
  const physics::SwapCount c = physics::countSwaps(trace);
  ASSERT_EQ(c.swaps, 39);
  EXPECT_NEAR(c.events.front().t_s, 3.34, 0.011);
  EXPECT_EQ(physics::swapsBetween(c.events, 0.0, 60.0), 19);
  const physics::SwapWindow w = physics::busiestWindow(c.events, 60.0, 120.0);
  EXPECT_EQ(w.swaps, 20);
  EXPECT_NEAR(w.start_s, 3.34, 0.011);
  EXPECT_EQ(physics::longestStreak(c.events, 4.5).swaps, 39);
}

}  // namespace
