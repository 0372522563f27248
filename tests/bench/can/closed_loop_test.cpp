// skillsynth-rt's loop over the CAN backends tracks a trajectory as well as
// the same loop on the mock HAL directly: the wire format, the SYNC/TPDO
// timing and the int16/int32 quantisation cost no more than a stated margin.
//
// Bound: the RMS error against the reference over the CAN drives is at most
// 1.1 x that of the direct mock loop + 1 mrad (the per mille current
// quantisation of 6078h is 5 mA, far below the PD's correction; the TPDO is
// sampled at the same instant the mock samples).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "can_bench.hpp"
#include "skillsynth/can/cia402.hpp"
#include "skillsynth/can/cia402_hardware.hpp"

namespace skillsynth::can::bench {
namespace {

constexpr double kAmplitudeRad = 0.2;
constexpr double kFrequencyHz = 0.5;

// RMS of (true position - reference) per actuator over `seconds` of a sine
// about the start pose, after one second of settling.
template <typename Loop, typename Truth>
std::vector<double> sineRms(Loop& loop, std::size_t n, const hal::JointVector& base, Truth truth) {
  const double w = 2.0 * std::numbers::pi * kFrequencyHz;
  std::vector<double> sum_sq(n, 0.0);
  std::size_t samples = 0;
  std::size_t cycles = 0;
  loop.stream(
      4.0,
      [&](double t, hal::JointVector& q, hal::JointVector& qd) {
        for (std::size_t i = 0; i < n; ++i) {
          q[i] = base[i] + kAmplitudeRad * std::sin(w * t);
          qd[i] = kAmplitudeRad * w * std::cos(w * t);
        }
      },
      [&](const rt::StateSample& s) {
        if (++cycles <= 500) {
          return;  // the sine starts with a velocity step: one second to settle
        }
        for (std::size_t i = 0; i < n; ++i) {
          const double e = truth(i) - s.reference_rad[i];
          sum_sq[i] += e * e;
        }
        ++samples;
      });
  for (double& v : sum_sq) {
    v = std::sqrt(v / static_cast<double>(samples));
  }
  return sum_sq;
}

TEST(CanClosedLoop, StartUpLeavesEveryDriveEnabledWithTheConfiguredObjects) {
  CanBench b("ur5.yaml");
  sim::DriveEmulator& drives = *b.rig->drives();
  for (std::size_t i = 0; i < b.robot.actuators.size(); ++i) {
    EXPECT_EQ(drives.driveState(i), cia402::DriveState::kOperationEnabled) << i;
    const sim::EmulatorObjects& od = drives.objects(i);
    EXPECT_EQ(od.mode, cia402::kModeCyclicSyncTorque);
    EXPECT_EQ(od.consumer_heartbeat, 0x007F0032U);  // node 127, 50 ms
    EXPECT_EQ(od.producer_heartbeat_ms, 100);
    EXPECT_EQ(od.abort_connection_option, 3);  // quick stop when the controller is lost
    EXPECT_TRUE(od.tpdoValid());
    EXPECT_TRUE(od.rpdoValid());
  }
  EXPECT_EQ(drives.counters().sdo_aborts, 0U);
  // 20 expedited writes per drive: 6060h, 605Ah, 6007h; RPDO1 1400h:01 (off),
  // 1600h:00, :01, :02, :00, 1400h:02, :01 (on); the same 7 for TPDO1 plus
  // 1A00h:03; 1017h; 1016h:01.
  EXPECT_EQ(drives.counters().sdo_answers, 6U * 20U);
}

TEST(CanClosedLoop, Ur5TracksASineAsWellAsTheDirectMockLoop) {
  CanBench b("ur5.yaml");
  const std::size_t n = b.robot.actuators.size();
  b.enableHere();
  hal::JointVector base{};
  const std::vector<double> can_rms =
      sineRms(*b.loop, n, base, [&](std::size_t i) { return b.rig->plant().truePositionRad(i); });
  EXPECT_EQ(b.loop->last().state, rt::SafetyState::kEnabled)
      << rt::toString(b.loop->status().fault) << " " << b.rig->backend().faultReport();

  rt::bench::BenchRig direct(rt::InterpolationMode::kLinear, b.robot);
  direct.enableAt(base, 1.5);
  const std::vector<double> mock_rms =
      sineRms(direct, n, base, [&](std::size_t i) { return direct.hardware().truePositionRad(i); });
  for (std::size_t i = 0; i < n; ++i) {
    std::printf("%-14s RMS over CAN %.5f rad, direct mock %.5f rad\n",
                b.robot.actuators[i].name.c_str(), can_rms[i], mock_rms[i]);
    EXPECT_LT(mock_rms[i], 0.05) << "the reference loop itself does not track";
    EXPECT_LE(can_rms[i], 1.1 * mock_rms[i] + 1e-3) << b.robot.actuators[i].name;
    EXPECT_GT(can_rms[i], 0.0);
  }
  // The drives really were commanded over the bus every cycle.
  EXPECT_GT(b.rig->drives()->counters().rpdos_taken, 6U * 2500U);
  EXPECT_EQ(b.rig->drives()->counters().heartbeat_losses, 0U);
}

TEST(CanClosedLoop, GifuHandOverPackedFramesTracksLikeTheDirectMockLoop) {
  CanBench b("gifu_hand.yaml");
  const std::size_t n = b.robot.actuators.size();
  ASSERT_EQ(n, 16U);
  hal::JointVector base{};
  for (std::size_t i = 0; i < n; ++i) {
    base[i] = 0.1;  // inside every Gifu joint's limits with the sine's amplitude
  }
  b.loop->enableAt(base, 1.5);
  const std::vector<double> can_rms =
      sineRms(*b.loop, n, base, [&](std::size_t i) { return b.rig->plant().truePositionRad(i); });
  EXPECT_EQ(b.loop->last().state, rt::SafetyState::kEnabled)
      << rt::toString(b.loop->status().fault) << " " << b.rig->backend().faultReport();
  rt::bench::BenchRig direct(rt::InterpolationMode::kLinear, b.robot);
  direct.enableAt(base, 1.5);
  const std::vector<double> mock_rms =
      sineRms(direct, n, base, [&](std::size_t i) { return direct.hardware().truePositionRad(i); });
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_LE(can_rms[i], 1.1 * mock_rms[i] + 1e-3) << b.robot.actuators[i].name;
  }
  // Every cycle's four command frames reached the hand and were answered:
  // (1.5 s enable + 4 s sine) at 500 Hz = 2750 cycles, plus start-up's.
  EXPECT_GE(b.rig->hand()->cycles(), 2750U);
}

}  // namespace
}  // namespace skillsynth::can::bench
