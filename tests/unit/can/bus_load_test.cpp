// Worst-case frame bits and bus load against figures computed by hand from
// Davis et al. 2007, eq. 1: 8n + 47 + floor((34 + 8n - 1) / 4) bits.

#include "skillsynth/can/bus_load.hpp"

#include <gtest/gtest.h>

namespace skillsynth::can {
namespace {

TEST(BusLoad, ClassicFrameBitsByHand) {
  EXPECT_EQ(classicFrameBits(0), 55U);         // 47 + floor(33 / 4) = 47 + 8
  EXPECT_EQ(classicFrameBits(1), 65U);         // 8 + 47 + floor(41 / 4) = 8 + 47 + 10
  EXPECT_EQ(classicFrameBits(4), 95U);         // 32 + 47 + floor(65 / 4) = 32 + 47 + 16
  EXPECT_EQ(classicFrameBits(8), 135U);        // 64 + 47 + floor(97 / 4) = 64 + 47 + 24
  EXPECT_EQ(classicFrameBits(8, true), 160U);  // 64 + 67 + floor(117 / 4) = 64 + 67 + 29
}

TEST(BusLoad, ThreeCia402DrivesOnOneMegabitBus) {
  // SYNC + 3 RPDO1 (4 bytes) + 3 TPDO1 (8 bytes) every 2 ms cycle, 3 drive
  // heartbeats every 100 ms (50 cycles), one controller heartbeat every 20 ms:
  // 55 + 3 * 95 + 3 * 135 + 3 * 65 / 50 + 65 / 10 = 755.4 bits = 755.4 us of 2000 us.
  const std::vector<FrameLoadEntry> frames = {{"SYNC", 0, 1, 1.0},
                                              {"RPDO1", 4, 3, 1.0},
                                              {"TPDO1", 8, 3, 1.0},
                                              {"drive heartbeat", 1, 3, 50.0},
                                              {"controller heartbeat", 1, 1, 10.0}};
  const BusLoad load = computeBusLoad(frames, BusTiming{1e6, 0.0, 0.002});
  EXPECT_NEAR(load.bits_per_cycle, 755.4, 1e-9);
  EXPECT_NEAR(load.time_per_cycle_s, 755.4e-6, 1e-12);
  EXPECT_NEAR(load.load, 0.3777, 1e-9);
  // At 500 kbit/s the same frames take twice the time.
  EXPECT_NEAR(computeBusLoad(frames, BusTiming{5e5, 0.0, 0.002}).load, 0.7554, 1e-9);
}

TEST(BusLoad, PackedHandFrames) {
  // 4 command + 4 feedback frames of 8 bytes: 8 * 135 = 1080 bits per 2 ms at 1 Mbit/s.
  const BusLoad load =
      computeBusLoad({{"cmd", 8, 4, 1.0}, {"fb", 8, 4, 1.0}}, BusTiming{1e6, 0.0, 0.002});
  EXPECT_NEAR(load.load, 0.54, 1e-12);
}

TEST(BusLoad, FdWithBitRateSwitchIsCheaperThanWithout) {
  const FdFrameBits brs = fdFrameBits(64, false, true);
  const FdFrameBits flat = fdFrameBits(64, false, false);
  EXPECT_EQ(brs.nominal_bits + brs.data_bits, flat.nominal_bits);
  // 64 data bytes dominate the data phase: at least 512 bits plus their stuffing.
  EXPECT_GE(brs.data_bits, 512U + 128U);
  const BusLoad fd =
      computeBusLoad({{"fd", 64, 1, 1.0, false, true, true}}, BusTiming{1e6, 5e6, 0.002});
  const BusLoad slow =
      computeBusLoad({{"fd", 64, 1, 1.0, false, true, false}}, BusTiming{1e6, 5e6, 0.002});
  EXPECT_LT(fd.load, slow.load / 3.0);
}

}  // namespace
}  // namespace skillsynth::can
