// The controller at its edges (issue 8): stalls, current and I2t limits,
// reference rate limits, setpoint stamps, per-actuator HAL status with a
// lost-frame tolerance, the position lost after an outage, and the smaller
// checks (NaN, setpoints counted only where they act). Each test fails on the
// code before the issue.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "controller_bench.hpp"
#include "skillsynth/rt/fault_monitor.hpp"
#include "skillsynth/rt/setpoint_validator.hpp"

namespace skillsynth::rt::testing {
namespace {

// Enables with the stream at the measured position and lets the ramp finish.
void enableAtRest(ControllerBench& bench) {
  bench.cycle();
  ASSERT_EQ(bench.state(), SafetyState::kDisabled);
  bench.command(CommandKind::kEnable);
  for (int k = 0; k < 300; ++k) {
    bench.offer(0.0, 0.0, bench.now());
    bench.cycle();
  }
  ASSERT_EQ(bench.state(), SafetyState::kEnabled) << toString(bench.status().fault);
}

void setCurrent(ControllerBench& bench, std::size_t i, double current_a) {
  bench.setAdcCode(i, hal::adcCodeFromCurrent(bench.config().actuators[i].adc, current_a));
}

// ---- gap 2: one long stall -------------------------------------------------

TEST(SafetyEdges, OneLongStallFaultsWhateverFollowsOnTime) {
  ControllerBench bench;
  enableAtRest(bench);
  // 100 ms late in one go (50 skipped periods): the old code counted one
  // overrun and reset the count on the next cycle on time.
  const auto stall_ns = static_cast<std::int64_t>(0.1e9);
  CycleTiming timing{true, stall_ns, false};
  hal::OutputFrame out;
  StateSample sample;
  bench.controller().cycle(bench.frame(), hal::HalStatus::kOk, timing, bench.now(), out, sample);
  EXPECT_EQ(bench.status().state, SafetyState::kFault);
  EXPECT_EQ(bench.status().fault, FaultCode::kStall);
  EXPECT_EQ(out.output[0], 0.0);
}

TEST(SafetyEdges, AStallWithinTheBudgetIsOnlyAnOverrun) {
  ControllerBench bench;
  enableAtRest(bench);
  const auto within_ns = static_cast<std::int64_t>(bench.config().safety.stall_fault_s * 1e9);
  hal::OutputFrame out;
  StateSample sample;
  bench.controller().cycle(bench.frame(), hal::HalStatus::kOk, CycleTiming{true, within_ns, false},
                           bench.now(), out, sample);
  EXPECT_EQ(bench.status().state, SafetyState::kEnabled);
  bench.controller().cycle(bench.frame(), hal::HalStatus::kOk,
                           CycleTiming{true, within_ns + 1, false}, bench.now(), out, sample);
  EXPECT_EQ(bench.status().fault, FaultCode::kStall);
}

TEST(SafetyEdges, AFailedSleepIsAClockFault) {
  ControllerBench bench;
  enableAtRest(bench);
  hal::OutputFrame out;
  StateSample sample;
  bench.controller().cycle(bench.frame(), hal::HalStatus::kOk, CycleTiming{false, 0, true},
                           bench.now(), out, sample);
  EXPECT_EQ(bench.status().fault, FaultCode::kClockError);
}

// ---- gap 3: current and I2t --------------------------------------------------

TEST(SafetyEdges, FilteredOvercurrentFaultsNamingTheActuator) {
  ControllerBench bench;  // current_max_a 2 A: current_fault_a 3 A by default
  enableAtRest(bench);
  setCurrent(bench, 1, 3.5);
  int cycles = 0;
  while (bench.state() == SafetyState::kEnabled && cycles < 100) {
    bench.cycle();
    ++cycles;
  }
  EXPECT_EQ(bench.status().fault, FaultCode::kCurrentLimit);
  EXPECT_EQ(bench.status().fault_joint, 1U);
  // Filtered (10 ms at 2 ms): 3.5 (1 - e^{-k/5}) passes 3 A at k = 5 * ln 7 = 9.7.
  EXPECT_EQ(cycles, 10);
  EXPECT_TRUE(bench.outputsZero());
}

TEST(SafetyEdges, ASingleCurrentSpikeDoesNotFault) {
  ControllerBench bench;
  enableAtRest(bench);
  setCurrent(bench, 0, 4.0);
  bench.cycle();
  setCurrent(bench, 0, 0.0);
  bench.cycles(50);
  EXPECT_EQ(bench.state(), SafetyState::kEnabled) << toString(bench.status().fault);
}

TEST(SafetyEdges, I2tSpendsItsBudgetAtTheComputedTime) {
  hal::RobotConfig config = benchRobot();
  for (auto& a : config.actuators) {
    a.limits.i2t_continuous_a = 1.0;
    a.limits.i2t_peak_time_s = 1.0;  // budget (2^2 - 1^2) * 1 s = 3 A^2 s
  }
  ControllerBench bench(config);
  enableAtRest(bench);
  // 1.8 A: below the current limit, (1.8^2 - 1) = 2.24 A^2 s per s -> 1.34 s.
  setCurrent(bench, 0, 1.8);
  int cycles = 0;
  while (bench.state() == SafetyState::kEnabled && cycles < 2000) {
    bench.offer(0.0, 0.0, bench.now());  // a live stream: no watchdog HOLD
    bench.cycle();
    ++cycles;
  }
  EXPECT_EQ(bench.status().fault, FaultCode::kI2t);
  EXPECT_EQ(bench.status().fault_joint, 0U);
  const double expected_cycles = 3.0 / (1.8 * 1.8 - 1.0) / 0.002;
  EXPECT_NEAR(cycles, expected_cycles, 10.0);  // the filter's 10 ms lag and A/D quantisation
}

// ---- gap 5: reference limits -------------------------------------------------

TEST(SafetyEdges, EnableRampFarAwayStaysWithinVelocityAndAccelerationLimits) {
  ControllerBench bench;  // ramp 0.5 s; 1.4 rad away: the old ramp peaked at 4.2 rad/s > 3
  bench.cycle();
  bench.command(CommandKind::kEnable);
  double prev_ref = 0.0;
  double prev_v = 0.0;
  double max_v = 0.0;
  double max_a = 0.0;
  const double v_max = bench.config().actuators[0].limits.velocity_max_rad_s;
  const double a_max = hal::accelerationMaxRadS2(bench.config().actuators[0].limits);
  for (int k = 0; k < 1500; ++k) {
    bench.offer(1.4, 0.0, bench.now());
    bench.cycle();
    const double ref = bench.sample().reference_rad[0];
    const double v = (ref - prev_ref) / 0.002;
    max_v = std::max(max_v, std::abs(v));
    max_a = std::max(max_a, std::abs(v - prev_v) / 0.002);
    prev_ref = ref;
    prev_v = v;
  }
  EXPECT_LE(max_v, v_max * (1.0 + 1e-9));
  EXPECT_LE(max_a, a_max * (1.0 + 1e-6));
  EXPECT_NEAR(prev_ref, 1.4, 1e-12);  // and it arrives
  EXPECT_GT(bench.status().reference_limited_cycles, 0U);
}

TEST(SafetyEdges, AHeldStepBecomesABoundedMove) {
  ControllerBench bench;
  enableAtRest(bench);
  const double v_max = bench.config().actuators[0].limits.velocity_max_rad_s;
  double prev = bench.sample().reference_rad[0];
  for (int k = 0; k < 400; ++k) {
    bench.offer(0.5, 0.0, bench.now());  // the same step, held by a live stream
    bench.cycle();
    const double ref = bench.sample().reference_rad[0];
    ASSERT_LE(std::abs(ref - prev), v_max * 0.002 * (1.0 + 1e-9)) << "cycle " << k;
    prev = ref;
  }
  EXPECT_NEAR(prev, 0.5, 1e-12);
}

TEST(SafetyEdges, FeedforwardAboveTheCurrentLimitIsRefused) {
  const hal::RobotConfig config = benchRobot();
  const SetpointLimits limits = setpointLimitsFrom(config);
  Setpoint sp;
  sp.sequence = 1;
  sp.stamp_ns = 1;
  sp.joint_count = 2;
  sp.feedforward_a[1] = 2.5;  // current_max_a is 2 A
  std::uint32_t bad = 99;
  EXPECT_EQ(validateSetpoint(sp, limits, 0, &bad), SetpointVerdict::kFeedforwardLimit);
  EXPECT_EQ(bad, 1U);
  sp.feedforward_a[1] = 2.0;
  EXPECT_EQ(validateSetpoint(sp, limits, 0), SetpointVerdict::kOk);
  sp.stamp_ns = -5;
  EXPECT_EQ(validateSetpoint(sp, limits, 0), SetpointVerdict::kBadStamp);
}

TEST(SafetyEdges, HostileStampsAreRefusedWithoutOverflow) {
  ControllerBench bench(benchRobot(), InterpolationMode::kLinear);
  enableAtRest(bench);
  const std::uint64_t applied = bench.status().setpoints_applied;
  Setpoint sp;
  sp.joint_count = 2;
  sp.sequence = 5000;
  sp.stamp_ns = std::numeric_limits<std::int64_t>::min();
  EXPECT_FALSE(bench.controller().offerSetpoint(sp, bench.now()));  // negative
  sp.sequence = 5001;
  sp.stamp_ns = std::numeric_limits<std::int64_t>::max();
  EXPECT_FALSE(bench.controller().offerSetpoint(sp, bench.now()));  // a leap of centuries
  sp.sequence = 5002;
  sp.stamp_ns = bench.now() - 3'000'000;  // before the last accepted stamp (now - 2 ms)
  EXPECT_FALSE(bench.controller().offerSetpoint(sp, bench.now()));  // backwards
  bench.cycle();
  EXPECT_EQ(bench.status().setpoints_refused, 3U);
  EXPECT_EQ(bench.status().setpoints_applied, applied);
}

// ---- gap 7: per-actuator HAL status ------------------------------------------

TEST(SafetyEdges, LostFramesWithinTheToleranceAreRidden) {
  ControllerBench bench;
  enableAtRest(bench);
  const unsigned tolerance = bench.config().safety.lost_frame_tolerance;
  ASSERT_GT(tolerance, 0U);
  for (unsigned k = 0; k < tolerance; ++k) {
    bench.frame().status[1] = hal::ActuatorStatus::kNoData;
    bench.cycle();
    ASSERT_EQ(bench.state(), SafetyState::kEnabled) << "lost frame " << k;
  }
  bench.frame().status[1] = hal::ActuatorStatus::kOk;
  bench.cycle();
  EXPECT_EQ(bench.state(), SafetyState::kEnabled);
  // A whole-frame timeout is a lost frame of every actuator: tolerated too
  // (the old code faulted on the first one, on joint 0).
  bench.cycle(hal::HalStatus::kTimeout);
  EXPECT_EQ(bench.state(), SafetyState::kEnabled);
}

TEST(SafetyEdges, LostFramesBeyondTheToleranceFaultNamingTheActuator) {
  ControllerBench bench;
  enableAtRest(bench);
  const unsigned tolerance = bench.config().safety.lost_frame_tolerance;
  unsigned cycles = 0;
  while (bench.state() == SafetyState::kEnabled && cycles < 100) {
    bench.frame().status[1] = hal::ActuatorStatus::kNoData;
    bench.cycle();
    ++cycles;
  }
  EXPECT_EQ(bench.status().fault, FaultCode::kLostFrames);
  EXPECT_EQ(bench.status().fault_joint, 1U);
  EXPECT_EQ(cycles, tolerance + 1);
  EXPECT_TRUE(bench.outputsZero());
}

TEST(SafetyEdges, ADeviceErrorNamesTheActuator) {
  ControllerBench bench;
  enableAtRest(bench);
  bench.frame().status[1] = hal::ActuatorStatus::kDeviceError;
  bench.cycle();
  EXPECT_EQ(bench.status().fault, FaultCode::kHalError);
  EXPECT_EQ(bench.status().fault_joint, 1U);
}

TEST(SafetyEdges, AnOutageBeyondTheUnwrapLeavesThePositionUnknownAndRefusesEnable) {
  hal::RobotConfig config = benchRobot();
  for (auto& a : config.actuators) {
    a.encoder.counter_bits = 16;  // 409 600 counts/rev at the joint: 32 768 = 0.5 rad
  }
  ControllerBench bench(config);
  bench.cycle();
  ASSERT_EQ(bench.state(), SafetyState::kDisabled);
  // At 2 x 3 rad/s a 2 ms cycle may move 0.012 rad: 40 cycles can wrap.
  for (int k = 0; k < 60; ++k) {
    bench.frame().status[0] = hal::ActuatorStatus::kNoData;
    bench.cycle();
  }
  EXPECT_EQ(bench.status().fault, FaultCode::kLostFrames);
  EXPECT_EQ(bench.status().fault_joint, 0U);
  bench.frame().status[0] = hal::ActuatorStatus::kOk;
  bench.cycle();
  EXPECT_FALSE(bench.controller().health(0).position_known);
  EXPECT_TRUE(bench.controller().health(1).position_known);
  bench.command(CommandKind::kReset);  // clears the fault ...
  bench.cycle();
  ASSERT_EQ(bench.state(), SafetyState::kDisabled);
  bench.command(CommandKind::kEnable);  // ... but not the unknown position
  bench.cycle();
  EXPECT_EQ(bench.state(), SafetyState::kDisabled);
  bench.command(CommandKind::kReset);  // the operator re-references in DISABLED
  bench.cycle();
  EXPECT_TRUE(bench.controller().health(0).position_known);
  bench.command(CommandKind::kEnable);
  bench.cycle();
  EXPECT_EQ(bench.state(), SafetyState::kEnabled);
}

TEST(SafetyEdges, AShortOutageIsUnwrappedAcrossTheGap) {
  hal::RobotConfig config = benchRobot();
  config.safety.lost_frame_tolerance = 10;
  ControllerBench bench(config);
  bench.cycle();
  for (int k = 0; k < 5; ++k) {
    bench.frame().status[0] = hal::ActuatorStatus::kNoData;
    bench.cycle();
  }
  bench.setPosition(0, 0.01);
  bench.frame().status[0] = hal::ActuatorStatus::kOk;
  bench.cycle();
  EXPECT_TRUE(bench.controller().health(0).position_known);
  EXPECT_NEAR(bench.sample().position_rad[0], 0.01, 1e-4);
  EXPECT_EQ(bench.state(), SafetyState::kDisabled);
}

// ---- gap 8: the smaller ones -------------------------------------------------

TEST(SafetyEdges, NanMeasurementsFailEveryCheck) {
  const hal::RobotConfig config = benchRobot();
  FaultMonitor monitor(config);
  JointMeasurement m;
  m.counts_changed = true;
  m.position_rad = std::nan("");
  EXPECT_NE(monitor.checkJoint(0, m, true, 0), FaultCode::kNone);
  m.position_rad = 0.0;
  m.velocity_rad_s = std::nan("");
  EXPECT_EQ(monitor.checkJoint(0, m, true, 0), FaultCode::kVelocityLimit);
  m.velocity_rad_s = 0.0;
  m.step_rad = std::nan("");
  EXPECT_EQ(monitor.checkJoint(0, m, true, 0), FaultCode::kEncoderJump);
  m.step_rad = 0.0;
  monitor.trackCurrent(0, std::nan(""));
  EXPECT_EQ(monitor.checkJoint(0, m, true, 0), FaultCode::kCurrentLimit);
}

TEST(SafetyEdges, SetpointsCountAsAppliedOnlyWhileEnabled) {
  ControllerBench bench;
  bench.cycle();
  for (int k = 0; k < 5; ++k) {
    bench.offer(0.0, 0.0, bench.now());
    bench.cycle();
  }
  EXPECT_EQ(bench.status().setpoints_applied, 0U);  // DISABLED: received, not applied
  bench.command(CommandKind::kEstop);
  bench.offer(0.0, 0.0, bench.now());
  bench.cycle();
  EXPECT_EQ(bench.status().setpoints_applied, 0U);
  bench.command(CommandKind::kReset);
  bench.command(CommandKind::kEnable);
  bench.offer(0.0, 0.0, bench.now());
  bench.cycle();
  EXPECT_EQ(bench.status().setpoints_applied, 1U);
}

}  // namespace
}  // namespace skillsynth::rt::testing
