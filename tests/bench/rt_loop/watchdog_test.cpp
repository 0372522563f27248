// The setpoint watchdog: once a stream has started, a stream older than
// safety.setpoint_timeout_s puts the supervisor in HOLD within one cycle of
// the timeout, and HOLD keeps the joints where they were (outputs live).

#include <gtest/gtest.h>

#include <cmath>

#include "bench_rig.hpp"

namespace skillsynth::rt::bench {
namespace {

TEST(BenchWatchdog, StaleStreamHoldsWithinOneCycleOfTheTimeout) {
  BenchRig rig;
  hal::JointVector q{};
  for (std::size_t i = 0; i < rig.joints(); ++i) {
    q[i] = 0.15;
  }
  rig.enableAt(q);
  // The last setpoint went in before the last cycle of enableAt; find it by
  // the state stream's setpoint stamp.
  const std::int64_t last_setpoint_ns = rig.last().setpoint_applied_ns;
  ASSERT_GT(last_setpoint_ns, 0);
  const auto timeout_ns =
      static_cast<std::int64_t>(std::llround(rig.config().safety.setpoint_timeout_s * 1e9));
  const std::int64_t period = rig.config().period_ns;

  std::int64_t hold_ns = -1;
  for (int k = 0; k < 500 && hold_ns < 0; ++k) {
    const StateSample& s = rig.cycle();
    if (s.state == SafetyState::kHold) {
      hold_ns = s.stamp_ns;
    } else {
      ASSERT_EQ(s.state, SafetyState::kEnabled);
    }
  }
  ASSERT_GT(hold_ns, 0) << "never went to HOLD";
  const std::int64_t late_ns = hold_ns - (last_setpoint_ns + timeout_ns);
  EXPECT_GE(late_ns, -period) << "HOLD came early";
  EXPECT_LE(late_ns, period) << "HOLD came " << late_ns << " ns after the timeout";
  EXPECT_EQ(rig.status().fault, FaultCode::kNone);

  // HOLD holds: half a second later the joints have not moved.
  for (int k = 0; k < 250; ++k) {
    ASSERT_EQ(rig.cycle().state, SafetyState::kHold);
  }
  for (std::size_t i = 0; i < rig.joints(); ++i) {
    EXPECT_NEAR(rig.hardware().truePositionRad(i), 0.15, 0.005) << i;
  }
}

}  // namespace
}  // namespace skillsynth::rt::bench
