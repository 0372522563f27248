#include "skillsynth/rt/setpoint_interpolator.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace skillsynth::rt {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kPeriodNs = 2 * kMs;
constexpr std::int64_t kMaxSegmentNs = 200 * kMs;
// The source's clock is unrelated to the RT clock: a large, arbitrary origin.
constexpr std::int64_t kSourceOrigin = 7'345'123'456'789'000;

Setpoint makeSetpoint(std::uint64_t seq, std::int64_t stamp_ns, double q0, double q1,
                      double v0 = 0.0, double ff0 = 0.0) {
  Setpoint sp;
  sp.sequence = seq;
  sp.stamp_ns = stamp_ns;
  sp.joint_count = 2;
  sp.position_rad[0] = q0;
  sp.position_rad[1] = q1;
  sp.velocity_rad_s[0] = v0;
  sp.feedforward_a[0] = ff0;
  return sp;
}

std::array<JointReference, 2> sampleAt(const SetpointInterpolator& interp, std::int64_t now_ns) {
  std::array<JointReference, 2> out{};
  EXPECT_TRUE(interp.sample(now_ns, out));
  return out;
}

TEST(SetpointInterpolatorTest, NothingBeforeTheFirstSetpoint) {
  const SetpointInterpolator interp(InterpolationMode::kLinear, 2, kMaxSegmentNs);
  std::array<JointReference, 2> out{};
  out[0].position_rad = 42.0;
  EXPECT_FALSE(interp.hasSetpoint());
  EXPECT_FALSE(interp.sample(0, out));
  EXPECT_EQ(out[0].position_rad, 42.0);
}

TEST(SetpointInterpolatorTest, HoldModeAppliesTheNewestAsGiven) {
  SetpointInterpolator interp(InterpolationMode::kHold, 2, kMaxSegmentNs);
  interp.push(makeSetpoint(1, kSourceOrigin, 0.1, -0.2, 0.3, 0.05), 10 * kMs);
  auto r = sampleAt(interp, 10 * kMs);
  EXPECT_EQ(r[0].position_rad, 0.1);
  EXPECT_EQ(r[0].velocity_rad_s, 0.3);
  EXPECT_EQ(r[0].feedforward_a, 0.05);
  EXPECT_EQ(r[1].position_rad, -0.2);
  r = sampleAt(interp, 28 * kMs);
  EXPECT_EQ(r[0].position_rad, 0.1);
  EXPECT_EQ(interp.newest().sequence, 1U);
}

// A kick in a prepared trajectory must stay a step: the reference holds the
// old value up to the cycle the new setpoint arrives, then the new one.
TEST(SetpointInterpolatorTest, HoldModeKeepsAStepAStep) {
  SetpointInterpolator interp(InterpolationMode::kHold, 2, kMaxSegmentNs);
  interp.push(makeSetpoint(1, kSourceOrigin, 0.0, 0.0), 0);
  for (std::int64_t t = 0; t < 34 * kMs; t += kPeriodNs) {
    ASSERT_EQ(sampleAt(interp, t)[0].position_rad, 0.0) << t;
  }
  interp.push(makeSetpoint(2, kSourceOrigin + 33'333'333, 0.08, 0.0), 34 * kMs);
  EXPECT_EQ(sampleAt(interp, 34 * kMs)[0].position_rad, 0.08);
  EXPECT_EQ(sampleAt(interp, 36 * kMs)[0].position_rad, 0.08);
}

TEST(SetpointInterpolatorTest, LinearFirstSetpointIsTakenAsIs) {
  SetpointInterpolator interp(InterpolationMode::kLinear, 2, kMaxSegmentNs);
  interp.push(makeSetpoint(1, kSourceOrigin, 0.4, 0.2, 9.0, 0.1), 5 * kMs);
  const auto r = sampleAt(interp, 5 * kMs);
  EXPECT_EQ(r[0].position_rad, 0.4);
  EXPECT_EQ(r[0].velocity_rad_s, 0.0);  // the slope, not the field
  EXPECT_EQ(r[0].feedforward_a, 0.1);
}

// Setpoint 2 arrives 20 ms (source clock) after setpoint 1: from its arrival
// the reference goes from 1's value to 2's in 20 ms (10 cycles), then holds.
TEST(SetpointInterpolatorTest, LinearRampsOverTheStampIntervalThenHolds) {
  SetpointInterpolator interp(InterpolationMode::kLinear, 2, kMaxSegmentNs);
  interp.push(makeSetpoint(1, kSourceOrigin, 0.0, 1.0, 0.0, 0.0), 5 * kMs);
  const std::int64_t arrival = 25 * kMs;
  interp.push(makeSetpoint(2, kSourceOrigin + 20 * kMs, 1.0, 0.5, 0.0, 0.2), arrival);
  for (int k = 0; k < 10; ++k) {
    const auto r = sampleAt(interp, arrival + k * kPeriodNs);
    ASSERT_DOUBLE_EQ(r[0].position_rad, 0.1 * k) << k;
    ASSERT_DOUBLE_EQ(r[0].velocity_rad_s, 50.0) << k;  // 1 rad / 20 ms
    ASSERT_DOUBLE_EQ(r[1].position_rad, 1.0 - 0.05 * k) << k;
    ASSERT_DOUBLE_EQ(r[1].velocity_rad_s, -25.0) << k;
    ASSERT_DOUBLE_EQ(r[0].feedforward_a, 0.02 * k) << k;
  }
  for (int k = 10; k < 40; ++k) {
    const auto r = sampleAt(interp, arrival + k * kPeriodNs);
    ASSERT_EQ(r[0].position_rad, 1.0) << k;
    ASSERT_EQ(r[0].velocity_rad_s, 0.0) << k;
    ASSERT_EQ(r[1].position_rad, 0.5) << k;
    ASSERT_EQ(r[0].feedforward_a, 0.2) << k;
  }
}

// 30 Hz stamps, arrivals jittered by the network and the 2 ms cycle grid:
// every segment starts at its arrival from the previous setpoint's value and
// lasts its stamp interval, whatever the arrival times.
TEST(SetpointInterpolatorTest, LinearWithJitteredArrivals) {
  constexpr std::int64_t kStampStep = 33'333'333;
  const std::vector<double> values{0.0, 0.3, 0.1, 0.1, -0.2, 0.4};
  // Arrival RT times: nominal 34 ms apart, some early, some late.
  const std::vector<std::int64_t> arrivals{0, 30 * kMs, 72 * kMs, 100 * kMs, 130 * kMs, 176 * kMs};
  SetpointInterpolator interp(InterpolationMode::kLinear, 2, kMaxSegmentNs);
  std::size_t next = 0;
  for (std::int64_t t = 0; t <= 260 * kMs; t += kPeriodNs) {
    while (next < arrivals.size() && arrivals[next] <= t) {
      interp.push(
          makeSetpoint(next + 1, kSourceOrigin + static_cast<std::int64_t>(next) * kStampStep,
                       values[next], 0.0),
          t);
      ++next;
    }
    // The expected reference from the newest setpoint k's arrival time a_k.
    const std::size_t k = next - 1;
    double expected = values[k];
    double expected_velocity = 0.0;
    if (k > 0) {
      const std::int64_t a_k = ((arrivals[k] + kPeriodNs - 1) / kPeriodNs) * kPeriodNs;
      const double elapsed = static_cast<double>(t - a_k);
      if (elapsed < static_cast<double>(kStampStep)) {
        expected_velocity = (values[k] - values[k - 1]) / (kStampStep * 1e-9);
        expected = values[k - 1] + (values[k] - values[k - 1]) * elapsed / kStampStep;
      }
    }
    const auto r = sampleAt(interp, t);
    ASSERT_NEAR(r[0].position_rad, expected, 1e-12) << "t = " << t;
    ASSERT_NEAR(r[0].velocity_rad_s, expected_velocity, 1e-9) << "t = " << t;
  }
  // Spot checks by hand. Setpoint 2 (0.3 -> 0.1) arrives at 72 ms: at 88 ms it is
  // 16 / 33.333333 of the way.
  SetpointInterpolator again(InterpolationMode::kLinear, 2, kMaxSegmentNs);
  again.push(makeSetpoint(1, kSourceOrigin, 0.3, 0.0), 30 * kMs);
  again.push(makeSetpoint(2, kSourceOrigin + kStampStep, 0.1, 0.0), 72 * kMs);
  EXPECT_NEAR(sampleAt(again, 88 * kMs)[0].position_rad, 0.3 - 0.2 * 16.0 / 33.333333, 1e-12);
  EXPECT_NEAR(sampleAt(again, 88 * kMs)[0].velocity_rad_s, -0.2 / 0.033333333, 1e-9);
  // An early arrival restarts from the previous setpoint's value.
  again.push(makeSetpoint(3, kSourceOrigin + 2 * kStampStep, 0.5, 0.0), 90 * kMs);
  EXPECT_DOUBLE_EQ(sampleAt(again, 90 * kMs)[0].position_rad, 0.1);
}

TEST(SetpointInterpolatorTest, OnlyStampDifferencesMatter) {
  std::vector<double> first;
  std::vector<double> second;
  for (const std::int64_t origin : {std::int64_t{0}, kSourceOrigin, -kSourceOrigin}) {
    SetpointInterpolator interp(InterpolationMode::kLinear, 2, kMaxSegmentNs);
    interp.push(makeSetpoint(1, origin, 0.0, 0.0), 1000 * kMs);
    interp.push(makeSetpoint(2, origin + 30 * kMs, 0.6, 0.0), 1034 * kMs);
    std::vector<double>& out = first.empty() ? first : second;
    out.clear();
    for (std::int64_t t = 1034 * kMs; t < 1080 * kMs; t += kPeriodNs) {
      out.push_back(sampleAt(interp, t)[0].position_rad);
    }
    if (&out == &second) {
      EXPECT_EQ(first, second);
    }
  }
  ASSERT_FALSE(first.empty());
  EXPECT_DOUBLE_EQ(first[5], 0.6 * 10.0 / 30.0);
}

TEST(SetpointInterpolatorTest, InterruptedOrDisorderedStampsStep) {
  SetpointInterpolator interp(InterpolationMode::kLinear, 2, kMaxSegmentNs);
  interp.push(makeSetpoint(1, kSourceOrigin, 0.0, 0.0), 0);
  // 2 s between stamps: the stream was interrupted, no 2 s crawl.
  interp.push(makeSetpoint(2, kSourceOrigin + 2000 * kMs, 0.5, 0.0), 2000 * kMs);
  EXPECT_EQ(sampleAt(interp, 2000 * kMs)[0].position_rad, 0.5);
  // Same stamp twice: nothing to interpolate over.
  interp.push(makeSetpoint(3, kSourceOrigin + 2000 * kMs, 0.7, 0.0), 2002 * kMs);
  EXPECT_EQ(sampleAt(interp, 2002 * kMs)[0].position_rad, 0.7);
  // Exactly the maximum segment still interpolates.
  interp.push(makeSetpoint(4, kSourceOrigin + 2200 * kMs, 0.9, 0.0), 2004 * kMs);
  EXPECT_DOUBLE_EQ(sampleAt(interp, 2104 * kMs)[0].position_rad, 0.8);
  interp.clear();
  EXPECT_FALSE(interp.hasSetpoint());
}

// Found by tests/fuzz dds_sample: stamps are the source's word, so two of them
// may be 2^63 apart (another host's clock, a corrupt sample). Their
// difference overflowed int64 (UB; wrapped, it looked like a 10 ms segment
// and the reference crawled from a stamp "after" the next one).
TEST(SetpointInterpolatorTest, StampsTooFarApartForInt64Step) {
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
  SetpointInterpolator interp(InterpolationMode::kLinear, 2, kMaxSegmentNs);
  interp.push(makeSetpoint(1, kMax, 0.0, 0.0), 0);
  // kMin + 10 ms - 1 - kMax wraps to +10 ms.
  interp.push(makeSetpoint(2, kMin + 10 * kMs - 1, 0.5, 0.0), 2 * kMs);
  EXPECT_EQ(sampleAt(interp, 7 * kMs)[0].position_rad, 0.5);
  interp.push(makeSetpoint(3, kMax, 0.25, 0.0), 4 * kMs);
  EXPECT_EQ(sampleAt(interp, 5 * kMs)[0].position_rad, 0.25);
}

}  // namespace
}  // namespace skillsynth::rt
