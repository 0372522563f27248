// Each injected fault behaves as stated in fault_injector.hpp.
#include <gtest/gtest.h>
#include <time.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "skillsynth/base/monotonic_clock.hpp"
#include "skillsynth/hal/conversions.hpp"
#include "skillsynth/hal/mock/mock_hardware.hpp"
#include "test_plant.hpp"

namespace skillsynth::hal::mock {
namespace {

using test::freeConfig;
using test::runCycles;

constexpr double kMovingOutput = 2.0;  // 9 rad/s at steady state: ~15 counts a cycle

std::uint32_t trueCounts(const MockHardware& mock, const RobotConfig& config) {
  return countsFromJointRad(config.actuators[0].encoder, mock.truePositionRad(0));
}

TEST(MockFaults, StuckEncoderFreezesTheCountsWhileTheJointMoves) {
  const RobotConfig config = freeConfig();
  MockHardware mock(config, MockOptions{});
  mock.start();
  const SensorFrame before = runCycles(mock, kMovingOutput, 100);
  const double position_before = mock.truePositionRad(0);
  mock.injectStuckEncoder(0);
  for (int k = 0; k < 100; ++k) {
    ASSERT_EQ(runCycles(mock, kMovingOutput, 1).encoder_counts[0], before.encoder_counts[0]);
  }
  EXPECT_GT(mock.truePositionRad(0) - position_before, 1.0);  // it kept moving
  mock.clearFaults();
  EXPECT_EQ(runCycles(mock, kMovingOutput, 0).encoder_counts[0], trueCounts(mock, config));
}

TEST(MockFaults, EncoderJumpAddsAPersistentOffset) {
  RobotConfig config = freeConfig();
  config.actuators[0].encoder.counter_bits = 16;
  MockHardware mock(config, MockOptions{});
  mock.start();
  EncoderDecoder decoder(config.actuators[0].encoder);
  decoder.reset(runCycles(mock, kMovingOutput, 10).encoder_counts[0]);
  const double offset_before = decoder.positionRad() - mock.truePositionRad(0);
  mock.injectEncoderJump(0, -5000);
  for (int k = 0; k < 50; ++k) {
    const SensorFrame frame = runCycles(mock, kMovingOutput, 1);
    // Wraps with the 16-bit counter like a real one.
    ASSERT_EQ(frame.encoder_counts[0], (trueCounts(mock, config) - 5000U) & 0xFFFFU);
    const double offset = decoder.update(frame.encoder_counts[0]) - mock.truePositionRad(0);
    ASSERT_NEAR(offset - offset_before, -5000.0 * decoder.radPerCount(), decoder.radPerCount());
  }
  mock.injectEncoderJump(0, 7000);  // accumulates
  const SensorFrame frame = runCycles(mock, kMovingOutput, 1);
  EXPECT_EQ(frame.encoder_counts[0], (trueCounts(mock, config) + 2000U) & 0xFFFFU);
}

TEST(MockFaults, AdcSaturationPinsTheTopCode) {
  const RobotConfig config = freeConfig(2);
  MockHardware mock(config, MockOptions{});
  mock.start();
  mock.injectAdcSaturation(1);
  for (const double output : {0.0, 1.0, -3.0}) {
    const SensorFrame frame = runCycles(mock, output, 20);
    EXPECT_EQ(frame.adc_codes[1], 65535);
    EXPECT_TRUE(isAdcSaturated(config.actuators[1].adc, frame.adc_codes[1]));
    EXPECT_EQ(frame.adc_codes[0], adcCodeFromCurrent(config.actuators[0].adc,
                                                     mock.trueCurrentA(0)));  // untouched
  }
  mock.clearFaults();
  const SensorFrame frame = runCycles(mock, 0.0, 500);
  EXPECT_EQ(frame.adc_codes[1], adcCodeFromCurrent(config.actuators[1].adc, mock.trueCurrentA(1)));
  EXPECT_FALSE(isAdcSaturated(config.actuators[1].adc, frame.adc_codes[1]));
}

TEST(MockFaults, DeadActuatorIgnoresItsOutput) {
  const RobotConfig config = freeConfig(2);
  MockOptions options;
  options.initial_position_rad[0] = 0.25;
  MockHardware mock(config, options);
  mock.start();
  mock.injectDeadActuator(0);
  const SensorFrame frame = runCycles(mock, 5.0, 200);
  EXPECT_EQ(mock.truePositionRad(0), 0.25);
  EXPECT_EQ(mock.trueVelocityRadS(0), 0.0);
  EXPECT_EQ(mock.trueCurrentA(0), 0.0);
  EXPECT_EQ(frame.adc_codes[0], adcCodeFromCurrent(config.actuators[0].adc, 0.0));
  EXPECT_GT(mock.truePositionRad(1), 1.0);  // the live one moves
  mock.clearFaults();
  (void)runCycles(mock, 5.0, 10);
  EXPECT_GT(mock.truePositionRad(0), 0.25);
}

using base::monotonicNs;

TEST(MockFaults, LateCycleDelaysExactlyTheNextRead) {
  MockHardware mock(freeConfig(), MockOptions{});
  mock.start();
  (void)runCycles(mock, 0.0, 3);
  const std::int64_t sim_before = mock.simTimeNs();
  constexpr std::int64_t kDelayNs = 3'000'000;
  mock.injectLateCycle(kDelayNs);
  EXPECT_EQ(mock.faults().pendingLateCycleNs(), kDelayNs);
  SensorFrame frame;
  const std::int64_t t0 = monotonicNs();
  ASSERT_EQ(mock.readFromRt(frame), HalStatus::kOk);
  // A lower bound only: the busy-wait cannot end early, however loaded the machine.
  EXPECT_GE(monotonicNs() - t0, kDelayNs);
  EXPECT_EQ(mock.faults().pendingLateCycleNs(), 0);  // one cycle only
  // Wall time only: the simulated plant did not jump.
  EXPECT_EQ(static_cast<std::int64_t>(frame.stamp_ns), sim_before);
}

TEST(MockFaults, ClearFaultsRestoresAHealthyPlant) {
  const RobotConfig config = freeConfig();
  MockHardware mock(config, MockOptions{});
  mock.start();
  mock.injectStuckEncoder(0);
  mock.injectEncoderJump(0, 100);
  mock.injectAdcSaturation(0);
  mock.injectDeadActuator(0);
  mock.injectLateCycle(1'000'000'000);
  mock.clearFaults();
  EXPECT_EQ(mock.faults().pendingLateCycleNs(), 0);
  const SensorFrame frame = runCycles(mock, 1.0, 100);
  EXPECT_EQ(frame.encoder_counts[0], trueCounts(mock, config));
  EXPECT_EQ(frame.adc_codes[0], adcCodeFromCurrent(config.actuators[0].adc, mock.trueCurrentA(0)));
  EXPECT_GT(mock.trueVelocityRadS(0), 1.0);
}

TEST(MockFaults, OutOfRangeIndicesAreIgnored) {
  MockHardware mock(freeConfig(), MockOptions{});
  mock.start();
  mock.injectStuckEncoder(kMaxJoints);
  mock.injectDeadActuator(1000);
  EXPECT_FALSE(mock.faults().encoderStuckFromRt(kMaxJoints));
  (void)runCycles(mock, 1.0, 10);
  EXPECT_GT(mock.trueVelocityRadS(0), 0.0);
}

// Injection from another thread while the loop runs (run it under TSan too).
TEST(MockFaults, InjectionFromAnotherThreadReachesTheRunningLoop) {
  MockHardware mock(freeConfig(), MockOptions{});
  mock.start();
  std::atomic<bool> stop{false};
  std::atomic<int> frozen_cycles{0};
  std::thread loop([&] {
    SensorFrame frame;
    OutputFrame out;
    out.actuator_count = 1;
    out.output[0] = kMovingOutput;
    std::uint32_t last = 0;
    while (!stop.load()) {
      (void)mock.readFromRt(frame);
      frozen_cycles.store(frame.encoder_counts[0] == last ? frozen_cycles.load() + 1 : 0);
      last = frame.encoder_counts[0];
      (void)mock.writeFromRt(out);
    }
  });
  const auto wait_for = [](const auto& condition) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (!condition() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::yield();
    }
    return condition();
  };
  // Let it get moving (counts change every cycle at speed), then freeze the encoder.
  EXPECT_TRUE(wait_for([&] { return mock.trueVelocityRadS(0) > 5.0; }));
  mock.injectStuckEncoder(0);
  EXPECT_TRUE(wait_for([&] { return frozen_cycles.load() >= 100; }));
  mock.clearFaults();
  EXPECT_TRUE(wait_for([&] { return frozen_cycles.load() == 0; }));
  stop.store(true);
  loop.join();
}

}  // namespace
}  // namespace skillsynth::hal::mock
