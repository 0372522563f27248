// The driver's code <-> volts conversions agree with comedilib's own
// comedi_to_phys / comedi_from_phys (libcomedi, linked into this test only),
// over every code of a 16-bit range and a sweep of voltages including the
// rails and beyond, for bipolar, unipolar and asymmetric ranges.

#include "skillsynth/drivers/daq/physical_range.hpp"

#include <comedilib.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace skillsynth::drivers::daq {
namespace {

struct Case {
  double min;
  double max;
  std::uint32_t maxdata;
};

class PhysicalRangeVsComedilib : public ::testing::TestWithParam<Case> {};

TEST_P(PhysicalRangeVsComedilib, ToPhysMatchesEveryCode) {
  const Case c = GetParam();
  comedi_range cr{c.min, c.max, UNIT_volt};
  const PhysicalRange r{c.min, c.max, RangeUnit::kVolt, c.maxdata};
  const enum comedi_oor_behavior old = comedi_set_global_oor_behavior(COMEDI_OOR_NUMBER);
  const std::uint32_t step = c.maxdata > 70000 ? c.maxdata / 65536 : 1;
  for (std::uint64_t code = 0; code <= c.maxdata; code += step) {
    const auto k = static_cast<std::uint32_t>(code);
    ASSERT_EQ(toPhysical(r, k), comedi_to_phys(k, &cr, c.maxdata)) << "code " << k;
  }
  ASSERT_EQ(toPhysical(r, c.maxdata), comedi_to_phys(c.maxdata, &cr, c.maxdata));
  comedi_set_global_oor_behavior(old);
}

TEST_P(PhysicalRangeVsComedilib, FromPhysMatchesAVoltageSweepIncludingBeyondTheRails) {
  const Case c = GetParam();
  comedi_range cr{c.min, c.max, UNIT_volt};
  const PhysicalRange r{c.min, c.max, RangeUnit::kVolt, c.maxdata};
  const double span = c.max - c.min;
  for (int i = -2000; i <= 22000; ++i) {
    const double v = c.min + span * (static_cast<double>(i) / 20000.0);
    ASSERT_EQ(fromPhysical(r, v), comedi_from_phys(v, &cr, c.maxdata)) << "value " << v;
  }
  // Exactly on every code's value and half a code either side (the rounding edges).
  const enum comedi_oor_behavior old = comedi_set_global_oor_behavior(COMEDI_OOR_NUMBER);
  const double lsb = span / c.maxdata;
  for (std::uint32_t code = 0; code <= std::min<std::uint32_t>(c.maxdata, 5000); ++code) {
    const double v = comedi_to_phys(code, &cr, c.maxdata);
    for (const double dv : {0.0, 0.5 * lsb, -0.5 * lsb, 0.49 * lsb, -0.49 * lsb}) {
      ASSERT_EQ(fromPhysical(r, v + dv), comedi_from_phys(v + dv, &cr, c.maxdata))
          << "value " << v + dv;
    }
  }
  comedi_set_global_oor_behavior(old);
}

TEST_P(PhysicalRangeVsComedilib, SaturationIsWhereComedilibReturnsNan) {
  const Case c = GetParam();
  comedi_range cr{c.min, c.max, UNIT_volt};
  const PhysicalRange r{c.min, c.max, RangeUnit::kVolt, c.maxdata};
  const enum comedi_oor_behavior old = comedi_set_global_oor_behavior(COMEDI_OOR_NAN);
  for (const std::uint32_t code : {0U, 1U, c.maxdata / 2, c.maxdata - 1, c.maxdata}) {
    EXPECT_EQ(isSaturated(r, code), std::isnan(comedi_to_phys(code, &cr, c.maxdata)))
        << "code " << code;
  }
  comedi_set_global_oor_behavior(old);
}

INSTANTIATE_TEST_SUITE_P(Ranges, PhysicalRangeVsComedilib,
                         ::testing::Values(Case{-10.0, 10.0, 0xFFFF}, Case{-5.0, 5.0, 0xFFF},
                                           Case{0.0, 10.0, 0xFFFF}, Case{-10.0, 10.0, 0xFFFFF},
                                           Case{-0.2, 4.7, 0x3FFF}));

TEST(PhysicalRange, ZeroVoltsOnASixteenBitBipolarDacIsCode32768) {
  const PhysicalRange r{-10.0, 10.0, RangeUnit::kVolt, 0xFFFF};
  EXPECT_EQ(fromPhysical(r, 0.0), 32768U);
  EXPECT_NEAR(toPhysical(r, 32768U), 10.0 / 65535.0, 1e-12);
}

TEST(PhysicalRange, NanCommandGivesTheCodeNearestZeroVolts) {
  const PhysicalRange r{-10.0, 10.0, RangeUnit::kVolt, 0xFFFF};
  EXPECT_EQ(fromPhysical(r, std::nan("")), fromPhysical(r, 0.0));
  const PhysicalRange unipolar{0.0, 10.0, RangeUnit::kVolt, 0xFFFF};
  EXPECT_EQ(fromPhysical(unipolar, std::nan("")), 0U);
}

TEST(PhysicalRange, NoMaxdataIsNanAndCodeZeroLikeComedilib) {
  const PhysicalRange r{-10.0, 10.0, RangeUnit::kVolt, 0};
  comedi_range cr{-10.0, 10.0, UNIT_volt};
  EXPECT_TRUE(std::isnan(toPhysical(r, 5)));
  EXPECT_TRUE(std::isnan(comedi_to_phys(5, &cr, 0)));
  EXPECT_EQ(fromPhysical(r, 1.0), comedi_from_phys(1.0, &cr, 0));
}

}  // namespace
}  // namespace skillsynth::drivers::daq
