// Raw device units <-> SI: encoder counts, A/D codes, output units.
#include "skillsynth/hal/conversions.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

namespace skillsynth::hal {
namespace {

constexpr double kPi = std::numbers::pi;

// 1000 counts per motor revolution through a 2:1 gear: 2000 counts per joint
// revolution, so one count is pi/1000 rad.
EncoderConfig encoder(unsigned bits, int sign = 1, double offset_rad = 0.0) {
  EncoderConfig c;
  c.counts_per_rev = 1000.0;
  c.gear_ratio = 2.0;
  c.sign = sign;
  c.offset_rad = offset_rad;
  c.counter_bits = bits;
  return c;
}

constexpr double kRadPerCount = kPi / 1000.0;  // 0.0031415926535897933

class EncoderWidth : public ::testing::TestWithParam<unsigned> {
 protected:
  [[nodiscard]] std::uint32_t modulusMinus(std::uint32_t n) const {
    // 2^bits - n, computed in 64 bits so that bits == 32 does not overflow.
    return static_cast<std::uint32_t>((std::uint64_t{1} << GetParam()) - n);
  }
  [[nodiscard]] std::uint64_t modulus() const { return std::uint64_t{1} << GetParam(); }
};

TEST_P(EncoderWidth, ResetReadsRawValueAsSignedCount) {
  EncoderDecoder d(encoder(GetParam()));
  d.reset(500);
  EXPECT_DOUBLE_EQ(d.positionRad(), kPi / 2.0);
  d.reset(modulusMinus(1));  // all ones: -1 count
  EXPECT_DOUBLE_EQ(d.positionRad(), -kRadPerCount);
}

TEST_P(EncoderWidth, WrapsForwardThroughTopOfCounter) {
  EncoderDecoder d(encoder(GetParam()));
  d.reset(modulusMinus(3));                           // -3 counts
  EXPECT_DOUBLE_EQ(d.update(2), 2.0 * kRadPerCount);  // +5 counts across the wrap
  EXPECT_DOUBLE_EQ(d.positionRad(), 0.006283185307179587);
}

TEST_P(EncoderWidth, WrapsBackwardThroughZero) {
  EncoderDecoder d(encoder(GetParam()));
  d.reset(2);
  EXPECT_DOUBLE_EQ(d.update(modulusMinus(3)), -3.0 * kRadPerCount);  // -5 counts
  EXPECT_DOUBLE_EQ(d.positionRad(), -0.00942477796076938);
}

TEST_P(EncoderWidth, AccumulatesBeyondTheCounterRangeBothWays) {
  EncoderDecoder d(encoder(GetParam()));
  d.reset(0);
  const std::uint64_t quarter = modulus() / 4;
  std::uint64_t raw = 0;
  for (int i = 0; i < 9; ++i) {  // 9 quarter turns of the counter forward
    raw = (raw + quarter) % modulus();
    (void)d.update(static_cast<std::uint32_t>(raw));
  }
  EXPECT_DOUBLE_EQ(d.positionRad(), 9.0 * static_cast<double>(quarter) * kRadPerCount);
  for (int i = 0; i < 13; ++i) {  // 13 back: 4 quarters below zero
    raw = (raw + modulus() - quarter) % modulus();
    (void)d.update(static_cast<std::uint32_t>(raw));
  }
  EXPECT_DOUBLE_EQ(d.positionRad(), -4.0 * static_cast<double>(quarter) * kRadPerCount);
}

TEST_P(EncoderWidth, CountsFromJointRadIsTheInverseOfAFreshReset) {
  const EncoderConfig c = encoder(GetParam(), -1, 0.25);
  EXPECT_EQ(countsFromJointRad(c, 0.25), 0U);
  // sign -1: a positive angle counts down, so it wraps below zero.
  EXPECT_EQ(countsFromJointRad(c, 0.25 + 3.0 * kRadPerCount), modulusMinus(3));
  EXPECT_EQ(countsFromJointRad(c, 0.25 - 3.0 * kRadPerCount), 3U);
  for (const double q : {-1.0, -0.3, 0.0, 0.7, 1.9}) {
    EncoderDecoder d(c);
    d.reset(countsFromJointRad(c, q));
    EXPECT_NEAR(d.positionRad(), q, kRadPerCount / 2.0) << "q = " << q;
  }
}

INSTANTIATE_TEST_SUITE_P(Bits, EncoderWidth, ::testing::Values(16U, 24U, 32U));

TEST(Encoder, SixteenBitCounterExactValues) {
  EncoderDecoder d(encoder(16));
  d.reset(65530);  // -6 counts
  EXPECT_DOUBLE_EQ(d.positionRad(), -6.0 * kRadPerCount);
  EXPECT_DOUBLE_EQ(d.update(10), 10.0 * kRadPerCount);  // +16 counts across 65535 -> 0
  EXPECT_DOUBLE_EQ(d.update(65526), -10.0 * kRadPerCount);
  // Bits above the counter width are ignored (a 16-bit board read into 32 bits).
  EXPECT_DOUBLE_EQ(d.update(0x1'0005U), 5.0 * kRadPerCount);
}

TEST(Encoder, TwentyFourBitCounterExactValues) {
  EncoderDecoder d(encoder(24));
  d.reset(0xFF'FFF0U);  // -16 counts
  EXPECT_DOUBLE_EQ(d.update(0x00'0010U), 16.0 * kRadPerCount);
}

TEST(Encoder, NegativeSignCountsTheOtherWay) {
  EncoderDecoder d(encoder(32, -1));
  EXPECT_DOUBLE_EQ(d.radPerCount(), -kRadPerCount);
  d.reset(100);
  EXPECT_DOUBLE_EQ(d.positionRad(), -100.0 * kRadPerCount);
  EXPECT_DOUBLE_EQ(d.update(150), -150.0 * kRadPerCount);
  EXPECT_DOUBLE_EQ(d.update(0xFFFF'FF9CU), 100.0 * kRadPerCount);  // -100 counts
}

TEST(Encoder, GearRatioDividesTheMotorAngle) {
  EncoderConfig c = encoder(32);
  c.counts_per_rev = 4096.0;
  c.gear_ratio = 100.0;  // 409600 counts per joint revolution
  EncoderDecoder d(c);
  EXPECT_DOUBLE_EQ(d.radPerCount(), 1.5339807878856412e-05);
  d.reset(102400);  // a quarter of a joint revolution
  EXPECT_DOUBLE_EQ(d.positionRad(), 1.5707963267948966);
  EXPECT_EQ(countsFromJointRad(c, -kPi), static_cast<std::uint32_t>(-204800));
}

TEST(Encoder, OffsetIsTheAngleAtCountZero) {
  EncoderDecoder d(encoder(16, 1, -0.5));
  d.reset(0);
  EXPECT_DOUBLE_EQ(d.positionRad(), -0.5);
  EXPECT_DOUBLE_EQ(d.update(1000), -0.5 + kPi);
  EXPECT_EQ(countsFromJointRad(encoder(16, 1, -0.5), -0.5 + kPi), 1000U);
}

TEST(Encoder, CountsFromJointRadRoundsToNearestCount) {
  const EncoderConfig c = encoder(32);
  EXPECT_EQ(countsFromJointRad(c, 10.4 * kRadPerCount), 10U);
  EXPECT_EQ(countsFromJointRad(c, 10.6 * kRadPerCount), 11U);
  EXPECT_EQ(countsFromJointRad(c, -10.6 * kRadPerCount), 0xFFFF'FFF5U);  // -11
}

TEST(Encoder, NonFiniteAngleGivesCountZero) {
  const EncoderConfig c = encoder(16);
  EXPECT_EQ(countsFromJointRad(c, std::numeric_limits<double>::quiet_NaN()), 0U);
  EXPECT_EQ(countsFromJointRad(c, std::numeric_limits<double>::infinity()), 0U);
}

// 12-bit converter over 0 .. 4.095 V: exactly 1 mV per code. The sensor gives
// 2 A/V around a 2.0475 V midpoint (offset binary): -4.095 A at code 0.
AdcConfig unipolarAdc() {
  AdcConfig c;
  c.bits = 12;
  c.volts_min = 0.0;
  c.volts_max = 4.095;
  c.amps_per_volt = 2.0;
  c.offset_a = -4.095;
  return c;
}

TEST(Adc, CodeToCurrentExactValues) {
  const AdcConfig c = unipolarAdc();
  EXPECT_DOUBLE_EQ(currentFromAdcCode(c, 0), -4.095);
  EXPECT_DOUBLE_EQ(currentFromAdcCode(c, 4095), 4.095);
  EXPECT_NEAR(currentFromAdcCode(c, 2048), 0.001, 1e-12);
  EXPECT_NEAR(currentFromAdcCode(c, 3000), 1.905, 1e-12);
}

TEST(Adc, BipolarSixteenBitRange) {
  AdcConfig c;
  c.bits = 16;
  c.volts_min = -10.0;
  c.volts_max = 10.0;
  c.amps_per_volt = 0.1;
  c.offset_a = 0.0;
  EXPECT_DOUBLE_EQ(currentFromAdcCode(c, 0), -1.0);
  EXPECT_DOUBLE_EQ(currentFromAdcCode(c, 65535), 1.0);
  EXPECT_EQ(adcCodeFromCurrent(c, 0.5), 49151);  // 49151.25 rounds down
  EXPECT_TRUE(isAdcSaturated(c, 65535));
  EXPECT_FALSE(isAdcSaturated(c, 65534));
}

TEST(Adc, CurrentToCodeRoundsAndInverts) {
  const AdcConfig c = unipolarAdc();
  EXPECT_EQ(adcCodeFromCurrent(c, 0.999), 2547);  // (0.999 + 4.095) / 2 = 2.547 V
  EXPECT_EQ(adcCodeFromCurrent(c, -4.095), 0);
  EXPECT_EQ(adcCodeFromCurrent(c, 4.095), 4095);
  for (const std::int32_t code : {1, 17, 2048, 3999, 4094}) {
    EXPECT_EQ(adcCodeFromCurrent(c, currentFromAdcCode(c, code)), code);
  }
}

TEST(Adc, CurrentToCodeSaturatesAtBothEnds) {
  const AdcConfig c = unipolarAdc();
  EXPECT_EQ(adcCodeFromCurrent(c, 4.2), 4095);
  EXPECT_EQ(adcCodeFromCurrent(c, 1e12), 4095);
  EXPECT_EQ(adcCodeFromCurrent(c, std::numeric_limits<double>::infinity()), 4095);
  EXPECT_EQ(adcCodeFromCurrent(c, -4.2), 0);
  EXPECT_EQ(adcCodeFromCurrent(c, -std::numeric_limits<double>::infinity()), 0);
  // NaN reads as a saturated code, so plausibility checks catch it.
  EXPECT_EQ(adcCodeFromCurrent(c, std::numeric_limits<double>::quiet_NaN()), 0);
}

TEST(Adc, SaturationFlagAtEitherEndOnly) {
  const AdcConfig c = unipolarAdc();
  EXPECT_TRUE(isAdcSaturated(c, 0));
  EXPECT_TRUE(isAdcSaturated(c, 4095));
  EXPECT_TRUE(isAdcSaturated(c, -3));  // out-of-range codes count as saturated
  EXPECT_TRUE(isAdcSaturated(c, 5000));
  EXPECT_FALSE(isAdcSaturated(c, 1));
  EXPECT_FALSE(isAdcSaturated(c, 2048));
  EXPECT_FALSE(isAdcSaturated(c, 4094));
}

// DAC volts: winding resistance 5 ohm through an amplifier of gain 1 V/V.
OutputConfig dacOutput() {
  OutputConfig c;
  c.units_per_amp = 5.0;
  c.min = -10.0;
  c.max = 10.0;
  return c;
}

TEST(Output, CurrentToVolts) {
  const OutputConfig c = dacOutput();
  EXPECT_DOUBLE_EQ(outputFromCurrent(c, 1.5), 7.5);
  EXPECT_DOUBLE_EQ(outputFromCurrent(c, -0.2), -1.0);
  EXPECT_DOUBLE_EQ(outputFromCurrent(c, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(currentFromOutput(c, 7.5), 1.5);
  EXPECT_DOUBLE_EQ(currentFromOutput(c, 25.0), 5.0);  // no saturation on the way back
}

TEST(Output, SaturatesAtBothEnds) {
  const OutputConfig c = dacOutput();
  EXPECT_DOUBLE_EQ(outputFromCurrent(c, 2.0), 10.0);
  EXPECT_DOUBLE_EQ(outputFromCurrent(c, 3.0), 10.0);
  EXPECT_DOUBLE_EQ(outputFromCurrent(c, -2.0), -10.0);
  EXPECT_DOUBLE_EQ(outputFromCurrent(c, -std::numeric_limits<double>::infinity()), -10.0);
  EXPECT_DOUBLE_EQ(outputFromCurrent(c, std::numeric_limits<double>::infinity()), 10.0);
}

TEST(Output, NanCommandGivesZeroOutput) {
  EXPECT_DOUBLE_EQ(outputFromCurrent(dacOutput(), std::numeric_limits<double>::quiet_NaN()), 0.0);
}

TEST(Output, DriveUnitsPerMilleOfRatedCurrent) {
  OutputConfig c;  // CiA 402 target torque: 1000 = rated (2.5 A here)
  c.units_per_amp = 400.0;
  c.min = -1000.0;
  c.max = 1000.0;
  EXPECT_DOUBLE_EQ(outputFromCurrent(c, 2.5), 1000.0);
  EXPECT_DOUBLE_EQ(outputFromCurrent(c, -1.25), -500.0);
  EXPECT_DOUBLE_EQ(outputFromCurrent(c, 4.0), 1000.0);
}

}  // namespace
}  // namespace skillsynth::hal
