#include "skillsynth/rt/reference_source.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

namespace skillsynth::rt {
namespace {

hal::RobotConfig twoJointConfig() {
  hal::RobotConfig c;
  c.name = "two";
  c.actuators.resize(2);
  c.actuators[0].name = "flex";
  c.actuators[0].limits.position_min_rad = -0.17;
  c.actuators[0].limits.position_max_rad = 1.57;
  c.actuators[1].name = "abd";
  c.actuators[1].limits.position_min_rad = -0.35;
  c.actuators[1].limits.position_max_rad = 0.35;
  return c;
}

TEST(ReferenceGenerator, StepKeepsInsideLimitsAndStepsAtTheConfiguredTime) {
  ReferenceOptions o;
  o.kind = ReferenceKind::kStep;
  o.step_rad = 0.2;
  o.step_at_s = 1.0;
  const ReferenceGenerator g(twoJointConfig(), o);
  // Base as close to 0 as the limits allow with a 0.05 rad margin.
  EXPECT_DOUBLE_EQ(g.baseRad(0), 0.0);
  EXPECT_DOUBLE_EQ(g.baseRad(1), 0.0);
  EXPECT_DOUBLE_EQ(g.positionRad(0, 999'999'999), 0.0);
  EXPECT_DOUBLE_EQ(g.positionRad(0, 1'000'000'000), 0.2);
  Setpoint s;
  g.fill(2'000'000'000, s);
  EXPECT_EQ(s.joint_count, 2U);
  EXPECT_DOUBLE_EQ(s.position_rad[1], 0.2);
  EXPECT_DOUBLE_EQ(s.velocity_rad_s[1], 0.0);
}

TEST(ReferenceGenerator, SineCentreMovesOffALimitAndFeedsVelocityForward) {
  ReferenceOptions o;
  o.kind = ReferenceKind::kSine;
  o.amplitude_rad = 0.2;
  o.frequency_hz = 0.5;
  const ReferenceGenerator g(twoJointConfig(), o);
  // -0.17 + 0.05 + 0.2 = 0.08: the trough stays 0.05 inside the lower limit.
  EXPECT_NEAR(g.baseRad(0), 0.08, 1e-12);
  EXPECT_DOUBLE_EQ(g.baseRad(1), 0.0);
  Setpoint s;
  g.fill(500'000'000, s);  // quarter period: the crest
  EXPECT_NEAR(s.position_rad[0], 0.28, 1e-12);
  EXPECT_NEAR(s.velocity_rad_s[0], 0.0, 1e-12);
  g.fill(0, s);
  EXPECT_NEAR(s.velocity_rad_s[1], 0.2 * std::numbers::pi, 1e-12);
}

TEST(ReferenceGenerator, AnExcursionWiderThanTheLimitsIsRefusedNamingTheJoint) {
  ReferenceOptions o;
  o.kind = ReferenceKind::kSine;
  o.amplitude_rad = 0.4;  // abd spans 0.7 rad, 0.8 + margins does not fit
  try {
    const ReferenceGenerator g(twoJointConfig(), o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("abd"), std::string::npos) << e.what();
  }
}

TEST(ReferenceSource, PolledSourceSendsAt30HzEnablesOnDisabledAndDrainsStates) {
  auto channels = std::make_unique<ControllerChannels>();
  ReferenceOptions o;
  o.auto_enable = true;
  ReferenceSource source(twoJointConfig(), o, *channels);
  StatusSnapshot status;
  status.state = SafetyState::kInit;
  status.referenced_mask = 0b11;  // both joints know their angle
  channels->status.write(status);
  const std::int64_t t0 = 5'000'000'000;
  const std::int64_t period = 2'000'000;
  for (int k = 0; k < 500; ++k) {  // 1 s of 2 ms cycles
    if (k == 10) {
      status.state = SafetyState::kDisabled;
      channels->status.write(status);
    }
    ASSERT_TRUE(channels->states.tryPush(StateSample{}));
    source.pollFromLoop(t0 + k * period);
  }
  // 30 Hz over [0, 1 s): sends at 0, 33.3, ..., 966.7 ms = 30 setpoints.
  EXPECT_EQ(source.setpointsSent(), 30U);
  EXPECT_EQ(source.setpointsRejected(), 0U);
  EXPECT_EQ(source.statesDrained(), 500U);
  EXPECT_TRUE(source.enableSent());
  Command c;
  ASSERT_TRUE(channels->commands.tryPop(c));
  EXPECT_EQ(c.kind, CommandKind::kEnable);
  EXPECT_FALSE(channels->commands.tryPop(c)) << "enable is sent once";
  Setpoint latest;
  ASSERT_TRUE(channels->setpoints.read(latest));
  EXPECT_EQ(latest.sequence, 30U);
  EXPECT_EQ(latest.joint_count, 2U);
}

TEST(ReferenceSource, AnUnreferencedRobotIsHomedOnceBeforeItIsEnabled) {
  auto channels = std::make_unique<ControllerChannels>();
  ReferenceOptions o;
  o.auto_enable = true;
  ReferenceSource source(twoJointConfig(), o, *channels);
  StatusSnapshot status;
  status.state = SafetyState::kDisabled;
  status.referenced_mask = 0b01;  // joint 1 not referenced
  channels->status.write(status);
  const std::int64_t period = 2'000'000;
  std::int64_t now = 5'000'000'000;
  const auto poll = [&](int cycles) {
    for (int k = 0; k < cycles; ++k) {
      source.pollFromLoop(now += period);
    }
  };
  poll(20);
  Command c;
  ASSERT_TRUE(channels->commands.tryPop(c));
  EXPECT_EQ(c.kind, CommandKind::kHome);
  EXPECT_EQ(c.joint_mask, 0U);  // every joint with a homing method
  EXPECT_FALSE(channels->commands.tryPop(c)) << "home is sent once";
  EXPECT_TRUE(source.homeSent());
  EXPECT_FALSE(source.enableSent());
  status.state = SafetyState::kHoming;
  channels->status.write(status);
  poll(20);
  EXPECT_FALSE(channels->commands.tryPop(c));
  // Back in DISABLED but a joint still unreferenced (the homing failed or was
  // aborted): no second home, no enable.
  status.state = SafetyState::kDisabled;
  channels->status.write(status);
  poll(20);
  EXPECT_FALSE(channels->commands.tryPop(c));
  status.referenced_mask = 0b11;
  channels->status.write(status);
  poll(20);
  ASSERT_TRUE(channels->commands.tryPop(c));
  EXPECT_EQ(c.kind, CommandKind::kEnable);
  EXPECT_TRUE(source.enableSent());
}

TEST(ReferenceSource, WithoutAutoEnableItNeverEnablesTheRobot) {
  auto channels = std::make_unique<ControllerChannels>();
  ReferenceSource source(twoJointConfig(), ReferenceOptions{}, *channels);
  StatusSnapshot status;
  status.state = SafetyState::kDisabled;
  channels->status.write(status);
  for (int k = 0; k < 100; ++k) {
    source.pollFromLoop(5'000'000'000 + k * 2'000'000);
  }
  EXPECT_GT(source.setpointsSent(), 0U);
  EXPECT_FALSE(source.enableSent());
  Command c;
  EXPECT_FALSE(channels->commands.tryPop(c)) << "the reference enabled the robot by itself";
}

TEST(ReferenceSource, ThreadedSourceStreamsUntilStopped) {
  auto channels = std::make_unique<ControllerChannels>();
  ReferenceSource source(twoJointConfig(), ReferenceOptions{}, *channels);
  source.start();
  Setpoint s;
  bool got = false;
  // Bounded wait on the condition (a first setpoint), not a fixed sleep.
  for (int i = 0; i < 2000 && !got; ++i) {
    got = channels->setpoints.read(s);
    if (!got) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  source.stop();
  source.stop();  // idempotent
  ASSERT_TRUE(got);
  EXPECT_GE(s.sequence, 1U);
  EXPECT_GE(source.setpointsSent(), 1U);
}

}  // namespace
}  // namespace skillsynth::rt
