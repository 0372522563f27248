#include "skillsynth/rt/fault_monitor.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace skillsynth::rt {
namespace {

constexpr std::int64_t kMs = 1'000'000;

hal::RobotConfig twoActuators() {
  hal::RobotConfig config;
  config.actuators.resize(2);
  for (auto& a : config.actuators) {
    a.limits.position_min_rad = -1.0;
    a.limits.position_max_rad = 1.5;
    a.limits.velocity_max_rad_s = 3.0;
    a.limits.current_max_a = 2.0;
  }
  config.safety.position_margin_rad = 0.05;
  config.safety.encoder_jump_rad = 0.5;
  config.safety.stuck_encoder_time_s = 0.2;
  config.safety.stuck_encoder_current_a = 0.0;  // half the limit: 1 A
  config.safety.overrun_fault_limit = 5;
  return config;
}

JointMeasurement still(double q = 0.0) {
  JointMeasurement m;
  m.position_rad = q;
  m.counts_changed = true;
  return m;
}

TEST(FaultMonitorTest, TooManyActuatorsThrows) {
  hal::RobotConfig config;
  config.actuators.resize(hal::kMaxJoints + 1);
  EXPECT_THROW(FaultMonitor{config}, std::invalid_argument);
}

TEST(FaultMonitorTest, PositionBeyondLimitByMoreThanTheMargin) {
  FaultMonitor monitor(twoActuators());
  EXPECT_EQ(monitor.checkJoint(0, still(1.549), false, 0), FaultCode::kNone);
  EXPECT_EQ(monitor.checkJoint(0, still(1.551), false, 0), FaultCode::kPositionLimit);
  EXPECT_EQ(monitor.checkJoint(1, still(-1.049), false, 0), FaultCode::kNone);
  EXPECT_EQ(monitor.checkJoint(1, still(-1.051), false, 0), FaultCode::kPositionLimit);
}

TEST(FaultMonitorTest, VelocityAboveLimit) {
  FaultMonitor monitor(twoActuators());
  JointMeasurement m = still();
  m.velocity_rad_s = -3.0;
  EXPECT_EQ(monitor.checkJoint(0, m, false, 0), FaultCode::kNone);
  m.velocity_rad_s = -3.001;
  EXPECT_EQ(monitor.checkJoint(0, m, false, 0), FaultCode::kVelocityLimit);
}

TEST(FaultMonitorTest, EncoderJumpWinsOverWhatItCauses) {
  FaultMonitor monitor(twoActuators());
  JointMeasurement m = still(0.3);
  m.step_rad = 0.5;
  EXPECT_EQ(monitor.checkJoint(1, m, false, 0), FaultCode::kNone);
  m.position_rad = 2.0;  // the jump also leaves the limits and spikes the velocity
  m.velocity_rad_s = 100.0;
  m.step_rad = -0.5001;
  EXPECT_EQ(monitor.checkJoint(1, m, false, 0), FaultCode::kEncoderJump);
}

TEST(FaultMonitorTest, AdcSaturation) {
  FaultMonitor monitor(twoActuators());
  JointMeasurement m = still();
  m.adc_saturated = true;
  EXPECT_EQ(monitor.checkJoint(0, m, false, 0), FaultCode::kAdcSaturation);
}

TEST(FaultMonitorTest, StuckEncoderAfterItsTimeWhileCommanded) {
  FaultMonitor monitor(twoActuators());
  JointMeasurement m = still();
  m.command_a = 1.01;
  // Cycle 0: the counts still moved.
  EXPECT_EQ(monitor.checkJoint(0, m, true, 0), FaultCode::kNone);
  m.counts_changed = false;
  // 0.2 s after the last move = 100 cycles of 2 ms.
  for (int k = 1; k < 100; ++k) {
    ASSERT_EQ(monitor.checkJoint(0, m, true, kMs * 2 * k), FaultCode::kNone) << k;
  }
  EXPECT_EQ(monitor.checkJoint(0, m, true, kMs * 2 * 100), FaultCode::kEncoderStuck);
}

TEST(FaultMonitorTest, StuckNeedsCommandAndArming) {
  FaultMonitor monitor(twoActuators());
  JointMeasurement m = still();
  m.counts_changed = false;
  m.command_a = 1.0;  // not above half the 2 A limit
  for (int k = 0; k <= 300; ++k) {
    ASSERT_EQ(monitor.checkJoint(0, m, true, kMs * 2 * k), FaultCode::kNone) << k;
  }
  m.command_a = -1.5;  // above, but outputs are off
  for (int k = 301; k <= 600; ++k) {
    ASSERT_EQ(monitor.checkJoint(0, m, false, kMs * 2 * k), FaultCode::kNone) << k;
  }
  // Armed from cycle 601: 0.2 s after the last cycle it did not hold (600).
  for (int k = 601; k < 700; ++k) {
    ASSERT_EQ(monitor.checkJoint(0, m, true, kMs * 2 * k), FaultCode::kNone) << k;
  }
  EXPECT_EQ(monitor.checkJoint(0, m, true, kMs * 2 * 700), FaultCode::kEncoderStuck);
}

TEST(FaultMonitorTest, ExplicitStuckCurrentAndTimerReset) {
  hal::RobotConfig config = twoActuators();
  config.safety.stuck_encoder_current_a = 0.25;
  FaultMonitor monitor(config);
  JointMeasurement m = still();
  m.counts_changed = false;
  m.command_a = 0.3;
  for (int k = 0; k < 100; ++k) {
    ASSERT_EQ(monitor.checkJoint(1, m, true, kMs * 2 * k), FaultCode::kNone) << k;
  }
  monitor.resetTimers();
  EXPECT_EQ(monitor.checkJoint(1, m, true, kMs * 2 * 100), FaultCode::kNone);
  EXPECT_EQ(monitor.checkJoint(1, m, true, kMs * 2 * 200), FaultCode::kEncoderStuck);
}

TEST(FaultMonitorTest, OverrunsPastTheConsecutiveLimit) {
  FaultMonitor monitor(twoActuators());
  for (int k = 0; k < 5; ++k) {
    ASSERT_FALSE(monitor.overrunFault(true)) << k;
  }
  EXPECT_FALSE(monitor.overrunFault(false));  // the run is broken
  EXPECT_EQ(monitor.consecutiveOverruns(), 0U);
  for (int k = 0; k < 5; ++k) {
    ASSERT_FALSE(monitor.overrunFault(true)) << k;
  }
  EXPECT_TRUE(monitor.overrunFault(true));  // the 6th in a row: more than 5
  EXPECT_EQ(monitor.consecutiveOverruns(), 6U);
}

TEST(FaultMonitorTest, JointsBeyondTheRobotAreIgnored) {
  FaultMonitor monitor(twoActuators());
  EXPECT_EQ(monitor.checkJoint(2, still(99.0), true, 0), FaultCode::kNone);
}

}  // namespace
}  // namespace skillsynth::rt
