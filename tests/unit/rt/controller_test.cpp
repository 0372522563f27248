// The Controller as a whole: one cycle = decode -> supervisor -> interpolation
// -> PD -> encode, driven cycle by cycle with a simulated clock.

#include "skillsynth/rt/controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include "controller_bench.hpp"

namespace skillsynth::rt {
namespace {

// These tests look at the PD, the interpolation and the ramp on their own:
// limits far above their steps, so the reference limiter passes them as they
// are (its own tests are in safety_edges_test.cpp).
void unboundReference(hal::RobotConfig& config) {
  for (auto& a : config.actuators) {
    a.limits.velocity_max_rad_s = 1000.0;
    a.limits.acceleration_max_rad_s2 = 1e7;
  }
}

using testing::benchRobot;
using testing::ControllerBench;
using testing::kMs;
using testing::kPeriodNs;

constexpr std::int64_t kSource = 5'000'000'000'000'000;  // the source's clock origin
constexpr double kKp = 5.0;
constexpr double kKd = 0.1;
constexpr double kUnitsPerAmp = 2.0;

double pd(double ref, double q, double qd, double kd = kKd) {
  return kKp * (ref - q) - kKd * 0.0 + kd * (0.0 - qd);
}

// The bench plant never moves by itself, so the default bench robot detects
// a stuck encoder only after 1000 s; these tests use the real 0.2 s.
hal::RobotConfig stuckDetecting() {
  hal::RobotConfig config = benchRobot();
  config.safety.stuck_encoder_time_s = 0.2;
  return config;
}

// DISABLED after one valid read.
void start(ControllerBench& bench) {
  bench.cycle();
  ASSERT_EQ(bench.state(), SafetyState::kDisabled);
}

// ENABLED with no stream, then displaced so the PD drives a non-zero output.
void enableWithOutput(ControllerBench& bench) {
  start(bench);
  bench.command(CommandKind::kEnable);
  bench.cycle();
  ASSERT_EQ(bench.state(), SafetyState::kEnabled);
  bench.setPosition(0, 0.01);
  bench.setPosition(1, -0.01);
  bench.cycles(2);
  ASSERT_EQ(bench.state(), SafetyState::kEnabled);
  ASSERT_NE(bench.outputs().output[0], 0.0);
  ASSERT_NE(bench.outputs().output[1], 0.0);
}

TEST(ControllerTest, RejectsTooManyActuatorsAndBadTiming) {
  hal::RobotConfig config = benchRobot();
  config.actuators.resize(hal::kMaxJoints + 1);
  EXPECT_THROW(Controller(config, {}), std::invalid_argument);
  config = benchRobot();
  config.velocity_filter_hz = 0.0;
  EXPECT_THROW(Controller(config, {}), std::invalid_argument);
  config = benchRobot();
  config.period_ns = 0;
  EXPECT_THROW(Controller(config, {}), std::invalid_argument);
  EXPECT_EQ(Controller(benchRobot(), {}).actuatorCount(), 2U);
}

TEST(ControllerTest, InitUntilTheFirstValidReadThenDisabled) {
  ControllerBench bench;
  bench.cycle(hal::HalStatus::kNotStarted);
  EXPECT_EQ(bench.state(), SafetyState::kInit);
  EXPECT_EQ(bench.outputs().actuator_count, 2U);
  EXPECT_TRUE(bench.outputsZero());
  bench.frame().actuator_count = 1;  // a frame of the wrong robot is no valid read either
  bench.cycle();
  EXPECT_EQ(bench.state(), SafetyState::kInit);
  bench.frame().actuator_count = 2;
  bench.command(CommandKind::kEnable);  // refused in INIT
  bench.setPosition(0, 0.25);
  bench.cycle();
  EXPECT_EQ(bench.state(), SafetyState::kDisabled);
  EXPECT_NEAR(bench.sample().position_rad[0], 0.25, 2e-5);  // absolute from the counter
  EXPECT_EQ(bench.sample().velocity_rad_s[0], 0.0);
  EXPECT_TRUE(bench.outputsZero());
  EXPECT_EQ(bench.status().cycles, 3U);
}

TEST(ControllerTest, DisabledOutputsExactlyZeroWhateverTheStream) {
  ControllerBench bench;
  start(bench);
  for (int k = 0; k < 50; ++k) {
    bench.offer(1.0, -1.0, kSource + kMs * 20 * k);
    bench.setPosition(0, 0.001 * k);
    bench.cycle();
    ASSERT_EQ(bench.state(), SafetyState::kDisabled);
    ASSERT_TRUE(bench.outputsZero());
    ASSERT_EQ(bench.sample().command_a[0], 0.0);
    ASSERT_EQ(bench.sample().reference_rad[0], bench.sample().position_rad[0]);
  }
}

TEST(ControllerTest, EnabledWithoutStreamHoldsThePositionAtEnableAndWaits) {
  ControllerBench bench;
  bench.setPosition(0, 0.3);
  bench.setPosition(1, -0.2);
  start(bench);
  bench.cycles(3);
  bench.command(CommandKind::kEnable);
  bench.cycle();
  ASSERT_EQ(bench.state(), SafetyState::kEnabled);
  const double q0_at_enable = bench.sample().position_rad[0];
  EXPECT_EQ(bench.sample().reference_rad[0], q0_at_enable);
  EXPECT_EQ(bench.sample().command_a[0], 0.0);  // no error, no motion yet
  // The robot drifts; the reference stays; 0.6 s without a stream is no timeout.
  for (int k = 1; k <= 300; ++k) {
    bench.setPosition(0, 0.3 + 0.00005 * std::min(k, 100));
    bench.cycle();
    ASSERT_EQ(bench.state(), SafetyState::kEnabled) << k;
    const StateSample& s = bench.sample();
    ASSERT_EQ(s.reference_rad[0], q0_at_enable);
    const double expected = pd(q0_at_enable, s.position_rad[0], s.velocity_rad_s[0]);
    ASSERT_DOUBLE_EQ(s.command_a[0], expected) << k;
    ASSERT_DOUBLE_EQ(bench.outputs().output[0], kUnitsPerAmp * expected) << k;
  }
  EXPECT_EQ(bench.status().setpoint_age_ns, -1);
}

TEST(ControllerTest, EnableIntoARunningStreamRampsFromTheMeasuredPosition) {
  ControllerBench bench;
  bench.setPosition(0, 0.2);
  bench.setPosition(1, -0.1);
  start(bench);
  bench.offer(0.8, 0.4, kSource);
  bench.cycle();
  bench.command(CommandKind::kEnable);
  bench.cycle();
  ASSERT_EQ(bench.state(), SafetyState::kEnabled);
  const double start0 = bench.sample().position_rad[0];
  const double start1 = bench.sample().position_rad[1];
  EXPECT_EQ(bench.sample().reference_rad[0], start0);
  EXPECT_EQ(bench.sample().reference_rad[1], start1);
  // Smoothstep over 0.5 s: at most 1.5 T / 0.5 s of the distance per cycle.
  const double bound0 = 1.5 * 0.002 / 0.5 * std::fabs(0.8 - start0);
  const double bound1 = 1.5 * 0.002 / 0.5 * std::fabs(0.4 - start1);
  double prev0 = start0;
  double prev1 = start1;
  double largest0 = 0.0;
  for (int k = 1; k <= 300; ++k) {
    if (k % 10 == 0) {
      bench.offer(0.8, 0.4, kSource + kMs * 2 * k);  // keep the stream alive
    }
    bench.cycle();
    ASSERT_EQ(bench.state(), SafetyState::kEnabled) << k;
    const double r0 = bench.sample().reference_rad[0];
    const double r1 = bench.sample().reference_rad[1];
    ASSERT_LE(std::fabs(r0 - prev0), bound0 + 1e-12) << k;
    ASSERT_LE(std::fabs(r1 - prev1), bound1 + 1e-12) << k;
    ASSERT_GE(r0, prev0) << k;  // monotonic towards the stream
    largest0 = std::fmax(largest0, r0 - prev0);
    prev0 = r0;
    prev1 = r1;
    if (k == 125) {  // half way: s = 1/2
      EXPECT_NEAR(r0, start0 + 0.5 * (0.8 - start0), 1e-12);
    }
  }
  EXPECT_GT(largest0, 0.99 * bound0);
  EXPECT_EQ(prev0, 0.8);  // exactly on the stream after the ramp
  EXPECT_EQ(prev1, 0.4);
}

TEST(ControllerTest, AStreamThatStartsLaterRampsFromThenWithoutAJump) {
  ControllerBench bench;
  bench.setPosition(0, 0.1);
  start(bench);
  bench.command(CommandKind::kEnable);
  bench.cycles(500);  // 1 s waiting
  const double held = bench.sample().reference_rad[0];
  bench.offer(0.6, 0.0, kSource);
  bench.cycle();
  EXPECT_EQ(bench.sample().reference_rad[0], held);  // ramp starts now, at 0
  for (int k = 1; k <= 125; ++k) {                   // 250 ms: half the ramp
    if (k % 20 == 0) {
      bench.offer(0.6, 0.0, kSource + kMs * 2 * k);
    }
    bench.cycle();
  }
  EXPECT_NEAR(bench.sample().reference_rad[0], held + 0.5 * (0.6 - held), 1e-12);
}

TEST(ControllerTest, WatchdogGoesToHoldInTheCycleTheSetpointIsTooOld) {
  ControllerBench bench;
  enableWithOutput(bench);
  const std::int64_t offered = bench.now();
  bench.offer(0.0, 0.0, kSource);
  // 0.2 s timeout at 2 ms: ages 0 .. 200 ms are fine, 202 ms is stale.
  for (int k = 0; k <= 100; ++k) {
    bench.cycle();
    ASSERT_EQ(bench.state(), SafetyState::kEnabled) << k;
    ASSERT_EQ(bench.status().setpoint_age_ns, bench.lastCycleNs() - offered);
  }
  EXPECT_EQ(bench.status().setpoint_age_ns, 200 * kMs);
  bench.setPosition(0, 0.012);
  bench.cycle();
  EXPECT_EQ(bench.state(), SafetyState::kHold);
  EXPECT_EQ(bench.status().setpoint_age_ns, 202 * kMs);
  // HOLD keeps the position measured at entry, damped, with outputs on.
  const double hold0 = bench.sample().position_rad[0];
  EXPECT_EQ(bench.sample().reference_rad[0], hold0);
  bench.setPosition(0, 0.016);
  bench.cycle();
  const StateSample& s = bench.sample();
  EXPECT_EQ(s.reference_rad[0], hold0);
  EXPECT_NE(s.velocity_rad_s[0], 0.0);  // so the damping term counts
  EXPECT_DOUBLE_EQ(s.command_a[0], pd(hold0, s.position_rad[0], s.velocity_rad_s[0]));
  EXPECT_NE(bench.outputs().output[0], 0.0);
  // A fresh stream does not leave HOLD by itself ...
  for (int k = 0; k < 50; ++k) {
    bench.offer(0.5, 0.0, kSource + kMs * 20 * (k + 1));
    bench.cycle();
    ASSERT_EQ(bench.state(), SafetyState::kHold);
  }
  // ... an explicit enable does, and ramps again from the measured position.
  bench.command(CommandKind::kEnable);
  bench.cycle();
  EXPECT_EQ(bench.state(), SafetyState::kEnabled);
  EXPECT_EQ(bench.sample().reference_rad[0], bench.sample().position_rad[0]);
  bench.offer(0.5, 0.0, kSource + kMs * 20 * 51);
  bench.cycle();
  EXPECT_GT(bench.sample().reference_rad[0], bench.sample().position_rad[0]);
  EXPECT_LT(bench.sample().reference_rad[0], 0.5);
}

TEST(ControllerTest, EnableAfterAStaleStreamWaitsForAFreshSetpoint) {
  ControllerBench bench;
  start(bench);
  bench.offer(0.4, 0.0, kSource);
  bench.cycles(200);  // 0.4 s: stale by the time we enable
  bench.command(CommandKind::kEnable);
  bench.cycles(200);
  EXPECT_EQ(bench.state(), SafetyState::kEnabled);  // no stream: holds and waits
  EXPECT_EQ(bench.sample().reference_rad[0], bench.sample().position_rad[0]);
  bench.offer(0.4, 0.0, kSource + 800 * kMs);
  bench.cycles(101);
  EXPECT_EQ(bench.state(), SafetyState::kEnabled);
  bench.cycle();  // 202 ms after that setpoint
  EXPECT_EQ(bench.state(), SafetyState::kHold);
}

TEST(ControllerTest, HoldUsesTheConfiguredDamping) {
  hal::RobotConfig config = benchRobot();
  config.safety.hold_damping_a_s_per_rad = 0.5;
  ControllerBench bench(config);
  enableWithOutput(bench);
  bench.command(CommandKind::kHold);
  bench.cycle();
  ASSERT_EQ(bench.state(), SafetyState::kHold);
  const double hold0 = bench.sample().position_rad[0];
  bench.setPosition(0, 0.015);
  bench.cycle();
  const StateSample& s = bench.sample();
  EXPECT_NE(s.velocity_rad_s[0], 0.0);
  EXPECT_DOUBLE_EQ(s.command_a[0], pd(hold0, s.position_rad[0], s.velocity_rad_s[0], 0.5));
}

TEST(ControllerTest, HoldSetpointFromTheStreamIsAnOperatorHold) {
  ControllerBench bench;
  enableWithOutput(bench);
  bench.offer(0.3, 0.0, kSource);
  bench.cycles(5);
  bench.offer(0.0, 0.0, kSource + 20 * kMs, SetpointMode::kHold);
  bench.cycle();
  EXPECT_EQ(bench.state(), SafetyState::kHold);
  EXPECT_EQ(bench.sample().reference_rad[0], bench.sample().position_rad[0]);
  EXPECT_EQ(bench.sample().setpoint_sequence, bench.setpointSequence());
}

TEST(ControllerTest, PdAndSaturationThroughTheOutputStage) {
  hal::RobotConfig config = benchRobot();
  config.safety.enable_ramp_s = 0.0;
  unboundReference(config);
  ControllerBench bench(config);
  start(bench);
  bench.offer(0.1, -0.05, kSource);
  bench.command(CommandKind::kEnable);
  bench.cycle();
  const StateSample& s = bench.sample();
  EXPECT_EQ(s.reference_rad[0], 0.1);
  EXPECT_DOUBLE_EQ(s.command_a[0], kKp * (0.1 - s.position_rad[0]));
  EXPECT_DOUBLE_EQ(bench.outputs().output[0], kUnitsPerAmp * s.command_a[0]);
  EXPECT_DOUBLE_EQ(s.command_a[1], kKp * (-0.05 - s.position_rad[1]));
  // 5 A/rad x 1 rad = 5 A, saturated at 2 A -> 4 output units; the same below.
  bench.offer(1.0, -1.0, kSource + 20 * kMs);
  bench.cycle();
  EXPECT_EQ(bench.sample().command_a[0], 2.0);
  EXPECT_EQ(bench.outputs().output[0], 4.0);
  EXPECT_EQ(bench.sample().command_a[1], -2.0);
  EXPECT_EQ(bench.outputs().output[1], -4.0);
}

TEST(ControllerTest, OutputUnitsSaturateToTheChannelRange) {
  hal::RobotConfig config = benchRobot();
  config.safety.enable_ramp_s = 0.0;
  unboundReference(config);
  config.actuators[0].output.max = 1.5;  // tighter than 2 A x 2 units/A
  ControllerBench bench(config);
  start(bench);
  bench.offer(1.0, 0.0, kSource);
  bench.command(CommandKind::kEnable);
  bench.cycle();
  EXPECT_EQ(bench.sample().command_a[0], 2.0);
  EXPECT_EQ(bench.outputs().output[0], 1.5);
}

TEST(ControllerTest, HoldInterpolationKeepsAStepWithinTheLimitsAStep) {
  hal::RobotConfig config = benchRobot();
  config.safety.enable_ramp_s = 0.0;
  unboundReference(config);
  ControllerBench bench(config, InterpolationMode::kHold);
  start(bench);
  bench.offer(0.1, 0.0, kSource);
  bench.command(CommandKind::kEnable);
  bench.cycles(16);
  EXPECT_EQ(bench.sample().reference_rad[0], 0.1);
  bench.offer(0.18, 0.0, kSource + 33 * kMs);  // a 4.6 deg kick
  bench.cycle();
  EXPECT_EQ(bench.sample().reference_rad[0], 0.18);
}

TEST(ControllerTest, LinearInterpolationThroughTheController) {
  hal::RobotConfig config = benchRobot();
  config.safety.enable_ramp_s = 0.0;
  unboundReference(config);
  ControllerBench bench(config, InterpolationMode::kLinear);
  start(bench);
  bench.offer(0.0, 0.0, kSource);
  bench.command(CommandKind::kEnable);
  bench.cycles(17);
  EXPECT_EQ(bench.sample().reference_rad[0], 0.0);
  bench.offer(0.34, 0.0, kSource + 34 * kMs);  // 17 cycles apart
  for (int k = 0; k < 17; ++k) {
    bench.cycle();
    ASSERT_NEAR(bench.sample().reference_rad[0], 0.02 * k, 1e-12) << k;
  }
  bench.cycles(3);
  EXPECT_EQ(bench.sample().reference_rad[0], 0.34);
}

// --- Every command in every state, through the whole Controller: the state
// after the next cycle, zero outputs exactly where the table says, the ack.

struct CommandRow {
  SafetyState from;
  CommandKind command;
  SafetyState to;
};

constexpr SafetyState kI = SafetyState::kInit;
constexpr SafetyState kD = SafetyState::kDisabled;
constexpr SafetyState kE = SafetyState::kEnabled;
constexpr SafetyState kH = SafetyState::kHold;
constexpr SafetyState kF = SafetyState::kFault;
constexpr SafetyState kX = SafetyState::kEstop;

class ControllerCommandTest : public ::testing::TestWithParam<CommandRow> {};

// Brings a fresh bench into `state`, with non-zero outputs in ENABLED/HOLD.
void driveTo(ControllerBench& bench, SafetyState state) {
  if (state == kI) {
    bench.cycle(hal::HalStatus::kNotStarted);
    return;
  }
  if (state == kE || state == kH) {
    enableWithOutput(bench);
    if (state == kH) {
      bench.command(CommandKind::kHold);
      bench.cycle();
      bench.setPosition(0, 0.0);  // away from the held position
      bench.cycle();
    }
    return;
  }
  start(bench);
  if (state == kF) {
    bench.setAdcCode(0, 0);
    bench.cycle();
    bench.setAdcCode(0, 32768);
  } else if (state == kX) {
    bench.command(CommandKind::kEstop);
    bench.cycle();
  }
}

TEST_P(ControllerCommandTest, FollowsTheTable) {
  const CommandRow row = GetParam();
  ControllerBench bench;
  driveTo(bench, row.from);
  ASSERT_EQ(bench.state(), row.from);
  bench.command(row.command);
  EXPECT_EQ(bench.status().last_command_sequence, bench.commandSequence());
  // INIT stays INIT only while no valid read arrives.
  bench.cycle(row.from == kI ? hal::HalStatus::kNotStarted : hal::HalStatus::kOk);
  EXPECT_EQ(bench.state(), row.to);
  EXPECT_EQ(bench.sample().state, row.to);
  const bool active = row.to == kE || row.to == kH;
  if (!active) {
    EXPECT_TRUE(bench.outputsZero());
    return;
  }
  // Active: a displacement from the reference drives the outputs.
  bench.setPosition(0, 0.005);
  bench.cycle();
  EXPECT_EQ(bench.state(), row.to);
  EXPECT_NE(bench.outputs().output[0], 0.0);
}

std::string commandRowName(const ::testing::TestParamInfo<CommandRow>& param_info) {
  static constexpr std::array<const char*, 5> kNames{"enable", "disable", "hold", "estop", "reset"};
  return "in_" + std::string(toString(param_info.param.from)) + "_" +
         kNames[static_cast<std::size_t>(param_info.param.command)];
}

INSTANTIATE_TEST_SUITE_P(
    AllStatesAllCommands, ControllerCommandTest,
    ::testing::Values(
        CommandRow{kI, CommandKind::kEnable, kI}, CommandRow{kI, CommandKind::kDisable, kI},
        CommandRow{kI, CommandKind::kHold, kI}, CommandRow{kI, CommandKind::kEstop, kX},
        CommandRow{kI, CommandKind::kReset, kI}, CommandRow{kD, CommandKind::kEnable, kE},
        CommandRow{kD, CommandKind::kDisable, kD}, CommandRow{kD, CommandKind::kHold, kD},
        CommandRow{kD, CommandKind::kEstop, kX}, CommandRow{kD, CommandKind::kReset, kD},
        CommandRow{kE, CommandKind::kEnable, kE}, CommandRow{kE, CommandKind::kDisable, kD},
        CommandRow{kE, CommandKind::kHold, kH}, CommandRow{kE, CommandKind::kEstop, kX},
        CommandRow{kE, CommandKind::kReset, kE}, CommandRow{kH, CommandKind::kEnable, kE},
        CommandRow{kH, CommandKind::kDisable, kD}, CommandRow{kH, CommandKind::kHold, kH},
        CommandRow{kH, CommandKind::kEstop, kX}, CommandRow{kH, CommandKind::kReset, kH},
        CommandRow{kF, CommandKind::kEnable, kF}, CommandRow{kF, CommandKind::kDisable, kF},
        CommandRow{kF, CommandKind::kHold, kF}, CommandRow{kF, CommandKind::kEstop, kX},
        CommandRow{kF, CommandKind::kReset, kD}, CommandRow{kX, CommandKind::kEnable, kX},
        CommandRow{kX, CommandKind::kDisable, kX}, CommandRow{kX, CommandKind::kHold, kX},
        CommandRow{kX, CommandKind::kEstop, kX}, CommandRow{kX, CommandKind::kReset, kD}),
    commandRowName);

// --- Faults: FAULT with zero outputs in the very cycle, latched until reset.

struct FaultCase {
  std::string name;
  FaultCode code;
  std::uint32_t joint;
  std::function<void(ControllerBench&)> inject;  // sets up the faulty frame
  hal::HalStatus status = hal::HalStatus::kOk;
  std::function<void(ControllerBench&)> heal;  // makes the frame good again
};

class ControllerFaultTest : public ::testing::TestWithParam<FaultCase> {};

TEST_P(ControllerFaultTest, ZeroOutputsInTheSameCycleAndLatched) {
  const FaultCase& c = GetParam();
  ControllerBench bench;
  enableWithOutput(bench);
  c.inject(bench);
  bench.cycle(c.status);
  EXPECT_EQ(bench.state(), SafetyState::kFault);
  EXPECT_EQ(bench.status().fault, c.code) << toString(bench.status().fault);
  EXPECT_EQ(bench.status().fault_joint, c.joint);
  EXPECT_TRUE(bench.outputsZero());
  EXPECT_EQ(bench.sample().command_a[0], 0.0);
  EXPECT_EQ(bench.sample().command_a[1], 0.0);
  EXPECT_EQ(bench.sample().state, SafetyState::kFault);
  // Latched: the condition goes away, the state and zero outputs stay.
  c.heal(bench);
  bench.command(CommandKind::kEnable);
  bench.cycles(20);
  EXPECT_EQ(bench.state(), SafetyState::kFault);
  EXPECT_EQ(bench.status().fault, c.code);
  EXPECT_TRUE(bench.outputsZero());
  // Reset -> DISABLED (still zero), then enable works again.
  bench.command(CommandKind::kReset);
  bench.cycle();
  EXPECT_EQ(bench.state(), SafetyState::kDisabled);
  EXPECT_EQ(bench.status().fault, FaultCode::kNone);
  EXPECT_TRUE(bench.outputsZero());
  bench.command(CommandKind::kEnable);
  bench.cycles(5);
  EXPECT_EQ(bench.state(), SafetyState::kEnabled);
}

void noop(ControllerBench& /*bench*/) {}

INSTANTIATE_TEST_SUITE_P(
    EachFault, ControllerFaultTest,
    ::testing::Values(FaultCase{"encoder_jump", FaultCode::kEncoderJump, 1,
                                [](ControllerBench& b) { b.setPosition(1, 0.6); },
                                hal::HalStatus::kOk, [](ControllerBench& b) { b.cycles(3); }},
                      FaultCase{"adc_saturated_high", FaultCode::kAdcSaturation, 1,
                                [](ControllerBench& b) { b.setAdcCode(1, 65535); },
                                hal::HalStatus::kOk,
                                [](ControllerBench& b) { b.setAdcCode(1, 32768); }},
                      FaultCase{"adc_saturated_low", FaultCode::kAdcSaturation, 0,
                                [](ControllerBench& b) { b.setAdcCode(0, 0); }, hal::HalStatus::kOk,
                                [](ControllerBench& b) { b.setAdcCode(0, 32768); }},
                      // A timeout is a lost frame of every actuator, tolerated up to
                      // safety.lost_frame_tolerance (safety_edges_test.cpp).
                      FaultCase{"hal_device_error", FaultCode::kHalError, 0, noop,
                                hal::HalStatus::kDeviceError, noop},
                      FaultCase{"hal_not_started", FaultCode::kHalError, 0, noop,
                                hal::HalStatus::kNotStarted, noop},
                      FaultCase{"frame_of_wrong_size", FaultCode::kHalError, 0,
                                [](ControllerBench& b) { b.frame().actuator_count = 3; },
                                hal::HalStatus::kOk,
                                [](ControllerBench& b) { b.frame().actuator_count = 2; }}),
    [](const ::testing::TestParamInfo<FaultCase>& param_info) { return param_info.param.name; });

TEST(ControllerFaults, PositionBeyondTheMargin) {
  // 1.55 rad away in one cycle would be an encoder jump: start near the limit.
  ControllerBench near;
  near.setPosition(1, 1.545);
  start(near);
  near.command(CommandKind::kEnable);
  near.cycle();
  near.setPosition(0, 0.01);
  near.cycles(3);
  ASSERT_EQ(near.state(), SafetyState::kEnabled);
  ASSERT_NE(near.outputs().output[0], 0.0);
  near.setPosition(1, 1.549);
  near.cycle();
  ASSERT_EQ(near.state(), SafetyState::kEnabled);
  near.setPosition(1, 1.5515);
  near.cycle();
  EXPECT_EQ(near.state(), SafetyState::kFault);
  EXPECT_EQ(near.status().fault, FaultCode::kPositionLimit);
  EXPECT_EQ(near.status().fault_joint, 1U);
  EXPECT_TRUE(near.outputsZero());
  near.setPosition(1, 1.4);  // back inside (slowly would not matter: latched)
  near.cycles(5);
  EXPECT_EQ(near.state(), SafetyState::kFault);
}

TEST(ControllerFaults, VelocityOnTheCycleTheFilteredEstimatePassesTheLimit) {
  ControllerBench bench;
  enableWithOutput(bench);
  bench.cycles(100);  // settle the filter
  double q = bench.sample().position_rad[0];
  int moving = 0;
  // 8 mrad per cycle = 4 rad/s: 1.87, 2.86, 3.39 rad/s after 1, 2, 3 cycles.
  while (bench.state() == SafetyState::kEnabled && moving < 10) {
    const double previous_velocity = bench.sample().velocity_rad_s[0];
    ASSERT_LE(std::fabs(previous_velocity), 3.0);
    q += 0.008;
    bench.setPosition(0, q);
    bench.cycle();
    ++moving;
  }
  EXPECT_EQ(moving, 3);
  EXPECT_GT(bench.sample().velocity_rad_s[0], 3.0);
  EXPECT_EQ(bench.status().fault, FaultCode::kVelocityLimit);
  EXPECT_EQ(bench.status().fault_joint, 0U);
  EXPECT_TRUE(bench.outputsZero());
}

TEST(ControllerTest, SkippedPeriodsDoNotFakeAVelocitySpike) {
  ControllerBench bench;
  start(bench);
  double q = 0.0;
  for (int k = 0; k < 50; ++k) {  // 2 rad/s, settled
    q += 0.004;
    bench.setPosition(0, q);
    bench.cycle();
  }
  ASSERT_NEAR(bench.sample().velocity_rad_s[0], 2.0, 0.01);
  bench.skipPeriods(2);  // the plant keeps moving over the three periods
  q += 3 * 0.004;
  bench.setPosition(0, q);
  bench.cycle(hal::HalStatus::kOk, true);
  EXPECT_NEAR(bench.sample().velocity_rad_s[0], 2.0, 0.01);
  EXPECT_EQ(bench.state(), SafetyState::kDisabled);
}

TEST(ControllerFaults, OverrunsPastTheConsecutiveLimit) {
  ControllerBench bench;
  enableWithOutput(bench);
  for (int k = 0; k < 5; ++k) {
    bench.cycle(hal::HalStatus::kOk, true);
    ASSERT_EQ(bench.state(), SafetyState::kEnabled) << k;
  }
  bench.cycle();  // a good cycle breaks the run
  for (int k = 0; k < 5; ++k) {
    bench.cycle(hal::HalStatus::kOk, true);
    ASSERT_EQ(bench.state(), SafetyState::kEnabled) << k;
  }
  bench.cycle(hal::HalStatus::kOk, true);
  EXPECT_EQ(bench.state(), SafetyState::kFault);
  EXPECT_EQ(bench.status().fault, FaultCode::kOverruns);
  EXPECT_EQ(bench.status().overruns, 11U);
  EXPECT_TRUE(bench.outputsZero());
}

TEST(ControllerFaults, StuckEncoderWhileCommandedAboveHalfTheLimit) {
  ControllerBench bench(stuckDetecting());
  start(bench);
  bench.command(CommandKind::kEnable);
  // The stream pulls towards 1 rad; the encoder never moves.
  int first_above = -1;
  int k = 0;
  for (; k < 400 && bench.state() == SafetyState::kEnabled; ++k) {
    if (k % 20 == 0) {
      bench.offer(1.0, 0.0, kSource + kMs * 2 * k);
    }
    bench.cycle();
    if (first_above < 0 && std::fabs(bench.sample().command_a[0]) > 1.0) {
      first_above = k;
    }
  }
  ASSERT_GE(first_above, 0);
  // The command above 1 A is seen from the next cycle; 0.2 s = 100 cycles
  // after the last cycle it was not.
  EXPECT_EQ(k - 1, first_above + 100);
  EXPECT_EQ(bench.state(), SafetyState::kFault);
  EXPECT_EQ(bench.status().fault, FaultCode::kEncoderStuck);
  EXPECT_EQ(bench.status().fault_joint, 0U);
  EXPECT_TRUE(bench.outputsZero());
}

TEST(ControllerFaults, AMovingEncoderIsNotStuck) {
  ControllerBench bench(stuckDetecting());
  start(bench);
  bench.command(CommandKind::kEnable);
  const std::uint32_t base = bench.counts(0);
  for (int k = 0; k < 400; ++k) {
    if (k % 20 == 0) {
      bench.offer(1.0, 0.0, kSource + kMs * 2 * k);
    }
    bench.setCounts(0, base + static_cast<std::uint32_t>(k % 2));  // dithers by one count
    bench.cycle();
    ASSERT_EQ(bench.state(), SafetyState::kEnabled) << k;
  }
  EXPECT_GT(std::fabs(bench.sample().command_a[0]), 1.0);
}

TEST(ControllerFaults, FaultsAreDetectedInDisabledToo) {
  ControllerBench bench;
  start(bench);
  bench.setAdcCode(0, 65535);
  bench.cycle();
  EXPECT_EQ(bench.state(), SafetyState::kFault);
  EXPECT_EQ(bench.status().fault, FaultCode::kAdcSaturation);
}

TEST(ControllerTest, EstopZeroesOutputsInTheSameCycleAndLatches) {
  ControllerBench bench;
  enableWithOutput(bench);
  bench.command(CommandKind::kEstop);
  bench.cycle();
  EXPECT_EQ(bench.state(), SafetyState::kEstop);
  EXPECT_EQ(bench.status().fault, FaultCode::kEstopCommand);
  EXPECT_TRUE(bench.outputsZero());
  bench.command(CommandKind::kEnable);
  bench.cycles(10);
  EXPECT_EQ(bench.state(), SafetyState::kEstop);
  EXPECT_TRUE(bench.outputsZero());
  bench.command(CommandKind::kReset);
  bench.cycle();
  EXPECT_EQ(bench.state(), SafetyState::kDisabled);
  EXPECT_EQ(bench.status().fault, FaultCode::kNone);
}

TEST(ControllerTest, DisableZeroesOutputsInTheNextCycle) {
  ControllerBench bench;
  enableWithOutput(bench);
  bench.command(CommandKind::kDisable);
  bench.cycle();
  EXPECT_EQ(bench.state(), SafetyState::kDisabled);
  EXPECT_TRUE(bench.outputsZero());
}

TEST(ControllerTest, CommandsAreAcknowledgedAcceptedOrRefused) {
  ControllerBench bench;
  start(bench);
  bench.command(CommandKind::kHold);  // refused in DISABLED
  EXPECT_EQ(bench.status().last_command_sequence, bench.commandSequence());
  EXPECT_EQ(bench.status().state, SafetyState::kDisabled);
  bench.command(CommandKind::kEnable);
  EXPECT_EQ(bench.status().last_command_sequence, bench.commandSequence());
  EXPECT_EQ(bench.status().state, SafetyState::kEnabled);  // visible before the next cycle
}

// Each command's result, with the reason and the state it was judged in,
// in the order applied (the comms thread reports them to the host).
TEST(ControllerTest, CommandOutcomesSayAcceptedOrRefusedAndWhy) {
  ControllerBench bench;
  start(bench);
  const auto last = [&] {
    const CommandOutcomeLog& log = bench.status().commands;
    return log.at(log.total - 1);
  };
  bench.command(CommandKind::kHold);  // refused in DISABLED
  EXPECT_EQ(bench.status().commands.total, 1U);
  EXPECT_EQ(last().sequence, bench.commandSequence());
  EXPECT_EQ(last().refusal, CommandRefusal::kNotAllowedInState);
  EXPECT_EQ(last().state, SafetyState::kDisabled);
  EXPECT_EQ(last().kind, static_cast<std::uint8_t>(CommandKind::kHold));
  bench.command(CommandKind::kDisable);  // already DISABLED: accepted, no change
  EXPECT_TRUE(last().accepted());
  EXPECT_EQ(bench.status().enable_epoch, 0U);
  bench.command(CommandKind::kEnable);
  EXPECT_TRUE(last().accepted());
  EXPECT_EQ(bench.status().enable_epoch, 1U);
  bench.command(CommandKind::kEnable);  // ENABLED already: refused, the epoch stays
  EXPECT_EQ(last().refusal, CommandRefusal::kNotAllowedInState);
  EXPECT_EQ(last().state, SafetyState::kEnabled);
  EXPECT_EQ(bench.status().enable_epoch, 1U);
  bench.command(CommandKind::kEstop);
  bench.command(CommandKind::kEstop);  // a second estop is not a failure
  EXPECT_TRUE(last().accepted());
  bench.command(CommandKind::kEnable);
  EXPECT_EQ(last().refusal, CommandRefusal::kNotAllowedInState);
  EXPECT_EQ(last().state, SafetyState::kEstop);
  bench.command(CommandKind::kReset);
  EXPECT_TRUE(last().accepted());
  EXPECT_EQ(last().state, SafetyState::kEstop);
  EXPECT_EQ(bench.status().commands.total, 8U);
  // The log keeps the last kCapacity outcomes in order.
  bench.command(CommandKind::kDisable);
  const CommandOutcomeLog& log = bench.status().commands;
  EXPECT_EQ(log.at(log.total - 1).sequence, bench.commandSequence());
  EXPECT_EQ(log.at(log.total - CommandOutcomeLog::kCapacity).sequence,
            bench.commandSequence() - CommandOutcomeLog::kCapacity + 1);
}

TEST(ControllerTest, StateSampleAndStatusCarryTheSetpointInForce) {
  ControllerBench bench;
  start(bench);
  EXPECT_EQ(bench.status().setpoint_age_ns, -1);
  EXPECT_EQ(bench.sample().setpoint_sequence, 0U);
  bench.cycles(3);
  const std::int64_t offered = bench.now();
  bench.offer(0.1, 0.2, kSource + 123);
  bench.cycle();
  const StateSample& s = bench.sample();
  EXPECT_EQ(s.setpoint_sequence, 1U);
  EXPECT_EQ(s.setpoint_stamp_ns, kSource + 123);
  EXPECT_EQ(s.setpoint_applied_ns, offered);
  EXPECT_EQ(s.stamp_ns, offered);
  EXPECT_EQ(s.cycle, 5U);
  EXPECT_EQ(s.joint_count, 2U);
  EXPECT_EQ(s.state, SafetyState::kDisabled);
  bench.cycles(4);
  EXPECT_EQ(bench.sample().setpoint_applied_ns, offered);  // first took effect then
  EXPECT_EQ(bench.status().setpoint_age_ns, 4 * kPeriodNs);
  EXPECT_EQ(bench.status().setpoints_applied, 0U);  // in DISABLED: in force, not applied
  EXPECT_EQ(bench.status().cycles, 9U);
  bench.offer(0.1, 0.2, kSource + 200);
  bench.offer(0.1, 0.2, kSource + 300);  // two in one cycle: the newest is in force
  bench.cycle();
  EXPECT_EQ(bench.sample().setpoint_sequence, 3U);
  EXPECT_EQ(bench.sample().setpoint_stamp_ns, kSource + 300);
  EXPECT_EQ(bench.status().setpoints_applied, 0U);
  // Measured current is decoded from the ADC (0.5 A/V, 20 V over 65535 codes).
  bench.setAdcCode(0, 32768 + 3277);
  bench.cycle();
  EXPECT_NEAR(bench.sample().current_a[0], 0.5 * (-10.0 + (32768 + 3277) * 20.0 / 65535.0), 1e-12);
}

// The velocity is differenced over the sensors' sampling stamps: an RT
// thread that wakes late (here up to 1.5 ms, alternating) reads a plant that
// was sampled on time, and must not see that jitter as motion.
TEST(ControllerTest, VelocityFollowsTheSamplingStampsNotTheWakeUpTime) {
  ControllerBench bench;
  start(bench);
  const double speed_rad_s = 1.0;
  const std::int64_t t0 = bench.now();
  double max_velocity = 0.0;
  for (int k = 1; k <= 500; ++k) {
    const std::int64_t sample_ns = t0 + k * kPeriodNs;
    bench.setPosition(0, speed_rad_s * static_cast<double>(k * kPeriodNs) * 1e-9);
    const std::int64_t late_ns = k % 2 == 0 ? 1'500'000 : 0;
    bench.shiftClock(late_ns);
    bench.cycleSampledAt(sample_ns);
    bench.shiftClock(-late_ns);
    if (k > 250) {
      max_velocity = std::max(max_velocity, bench.sample().velocity_rad_s[0]);
    }
  }
  // Encoder quantisation alone: well under 1 % at 1 rad/s after the filter.
  EXPECT_NEAR(bench.sample().velocity_rad_s[0], speed_rad_s, 0.01);
  EXPECT_LT(max_velocity, speed_rad_s * 1.01);
}

}  // namespace
}  // namespace skillsynth::rt
