// Encoder and A/D channels of the mock: encoded with hal/conversions, so the
// decoders see exactly one count per radPerCount and the converter's clamp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "skillsynth/hal/conversions.hpp"
#include "skillsynth/hal/mock/mock_hardware.hpp"
#include "test_plant.hpp"

namespace skillsynth::hal::mock {
namespace {

using test::freeConfig;
using test::outputForStallTorque;
using test::runCycles;
using test::testConfig;

TEST(MockSensors, EncoderQuantisesToOneCountPerRadPerCount) {
  const RobotConfig config = testConfig(2);
  const EncoderDecoder reference(config.actuators[0].encoder);
  const double rpc = reference.radPerCount();
  EXPECT_NEAR(rpc, 2.0 * std::numbers::pi / (512.0 * 10.0), 1e-15);
  MockOptions options;
  options.initial_position_rad[0] = 1000.4 * rpc;  // rounds down to count 1000
  options.initial_position_rad[1] = 1000.6 * rpc;  // rounds up to 1001
  MockHardware mock(config, options);
  mock.start();
  const SensorFrame frame = runCycles(mock, 0.0, 0);
  EXPECT_EQ(frame.encoder_counts[0], 1000U);
  EXPECT_EQ(frame.encoder_counts[1], 1001U);
}

TEST(MockSensors, DecodedAngleStaysWithinHalfACountOfTruthWhileMoving) {
  for (const int sign : {1, -1}) {
    RobotConfig config = freeConfig();
    config.actuators[0].encoder.sign = sign;
    config.actuators[0].encoder.offset_rad = 0.2;
    MockHardware mock(config, MockOptions{});
    mock.start();
    EncoderDecoder decoder(config.actuators[0].encoder);
    SensorFrame frame = runCycles(mock, 0.0, 0);
    decoder.reset(frame.encoder_counts[0]);
    const double half_count = 0.5 * std::abs(decoder.radPerCount()) + 1e-12;
    EXPECT_LE(std::abs(decoder.positionRad() - mock.truePositionRad(0)), half_count);
    const double out = outputForStallTorque(config.actuators[0], 0.02);
    for (int k = 0; k < 2000; ++k) {
      frame = runCycles(mock, out, 1);
      ASSERT_LE(std::abs(decoder.update(frame.encoder_counts[0]) - mock.truePositionRad(0)),
                half_count)
          << "cycle " << k << " sign " << sign;
    }
    EXPECT_GT(mock.truePositionRad(0), 1.0);  // it did move, across many counts
  }
}

TEST(MockSensors, SixteenBitCounterWrapsAndDecoderFollows) {
  RobotConfig config = freeConfig();
  config.actuators[0].encoder.counter_bits = 16;  // 65536 counts = 80.4 rad of joint
  MockHardware mock(config, MockOptions{});
  mock.start();
  EncoderDecoder decoder(config.actuators[0].encoder);
  SensorFrame frame = runCycles(mock, 0.0, 0);
  decoder.reset(frame.encoder_counts[0]);
  std::uint32_t max_counts = 0;
  for (int k = 0; k < 3000; ++k) {  // ~49 rad/s: 0.1 rad, 80 counts a cycle
    frame = runCycles(mock, 10.0, 1);
    max_counts = std::max(max_counts, frame.encoder_counts[0]);
    ASSERT_NEAR(decoder.update(frame.encoder_counts[0]), mock.truePositionRad(0),
                0.5 * decoder.radPerCount() + 1e-12);
  }
  EXPECT_LE(max_counts, 0xFFFFU);
  EXPECT_GT(mock.truePositionRad(0), 3.0 * 80.4);  // wrapped at least three times
}

TEST(MockSensors, AdcCodeIsTheConvertersCodeOfTheCurrent) {
  const RobotConfig config = freeConfig();
  const AdcConfig& adc = config.actuators[0].adc;
  MockHardware mock(config, MockOptions{});
  mock.start();
  EXPECT_EQ(runCycles(mock, 0.0, 0).adc_codes[0], adcCodeFromCurrent(adc, 0.0));
  EXPECT_EQ(adcCodeFromCurrent(adc, 0.0), 32768);
  // At speed the current is small and inside the range: decoded within half an LSB.
  const SensorFrame frame = runCycles(mock, 1.0, 2000);  // 0.06 A at 4 rad/s
  const double lsb_a = 20.0 / 65535.0 * 0.05;
  EXPECT_NEAR(currentFromAdcCode(adc, frame.adc_codes[0]), mock.trueCurrentA(0),
              0.5 * lsb_a + 1e-12);
  EXPECT_GT(mock.trueCurrentA(0), 10.0 * lsb_a);
}

TEST(MockSensors, StallCurrentBeyondRangeSaturatesThroughTheConverterClamp) {
  const RobotConfig config = testConfig();
  const AdcConfig& adc = config.actuators[0].adc;
  // 10 V / 10 ohm = 1 A near standstill, twice the +-0.5 A range.
  for (const double volts : {10.0, -10.0}) {
    MockHardware mock(config, MockOptions{});
    mock.start();
    const SensorFrame frame = runCycles(mock, volts, 1);
    EXPECT_EQ(frame.adc_codes[0], volts > 0 ? 65535 : 0);
    EXPECT_TRUE(isAdcSaturated(adc, frame.adc_codes[0]));
  }
}

TEST(MockSensors, AdcNoiseHasTheConfiguredStandardDeviation) {
  RobotConfig config = freeConfig();
  config.actuators[0].plant.adc_noise_a = 0.01;  // 655 LSB: quantisation is negligible
  const AdcConfig& adc = config.actuators[0].adc;
  MockOptions options;
  options.seed = 42;
  MockHardware mock(config, options);
  mock.start();
  constexpr int kSamples = 20000;
  double sum = 0.0;
  double sum_sq = 0.0;
  SensorFrame frame;
  for (int k = 0; k < kSamples; ++k) {
    ASSERT_EQ(mock.readFromRt(frame), HalStatus::kOk);  // at rest, zero current
    const double i = currentFromAdcCode(adc, frame.adc_codes[0]);
    sum += i;
    sum_sq += i * i;
  }
  const double mean = sum / kSamples;
  const double sd = std::sqrt(sum_sq / kSamples - mean * mean);
  std::printf("adc noise: mean %.3e A, sd %.5f A (configured 0.01)\n", mean, sd);
  EXPECT_NEAR(mean, 0.0, 3.0 * 0.01 / std::sqrt(kSamples) + 1e-5);
  EXPECT_NEAR(sd, 0.01, 0.03 * 0.01);
}

}  // namespace
}  // namespace skillsynth::hal::mock
