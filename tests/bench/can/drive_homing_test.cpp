// CiA 402 drive-side homing (issue 20) on the virtual bus: joints with
// homing.method drive get homing method (6098h) and home offset (607Ch) by
// SDO, are homed in mode 6 by controlword bit 4 until the statusword shows
// homing attained, then run in mode 10 as the others; they are referenced
// from the first read, and a drive that reports a homing error stops the
// start-up naming the joint.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "../rt_loop/bench_rig.hpp"
#include "can_bench.hpp"
#include "skillsynth/can/cia402.hpp"
#include "skillsynth/can/sim/virtual_can_rig.hpp"
#include "skillsynth/hal/conversions.hpp"

namespace skillsynth::can::bench {
namespace {

constexpr std::size_t kPan = 0;    // shoulder_pan
constexpr std::size_t kWrist = 3;  // wrist_1

hal::RobotConfig ur5WithDriveHoming(int method) {
  hal::RobotConfig robot = hal::loadRobotConfig(configPath("ur5.yaml"));
  for (const std::size_t i : {kPan, kWrist}) {
    robot.actuators[i].homing.method = hal::HomingMethod::kDrive;
    robot.actuators[i].homing.drive_method = method;
  }
  robot.actuators[kPan].homing.drive_offset_rad = 0.25;
  robot.actuators[kWrist].homing.drive_offset_rad = -0.1;
  return robot;
}

TEST(CanDriveHoming, TheDrivesHomeInStartAndTheirJointsAreReferencedAtOnce) {
  const hal::RobotConfig robot = ur5WithDriveHoming(cia402::kHomingOnCurrentPosition);
  sim::VirtualCanRig rig(robot, loadCanConfig(configPath("ur5.yaml"), robot));
  rt::bench::BenchRig loop(rt::InterpolationMode::kLinear, robot, rig.hardware());
  const rt::StateSample& s = loop.cycle();
  ASSERT_EQ(s.state, rt::SafetyState::kDisabled);
  EXPECT_EQ(loop.status().referenced_mask, 0b111111U);
  // The plant sits at 0; the homed joints read their home offset, to a count.
  for (const std::size_t i : {kPan, kWrist}) {
    const double count = std::abs(hal::EncoderDecoder(robot.actuators[i].encoder).radPerCount());
    EXPECT_NEAR(s.position_rad[i], robot.actuators[i].homing.drive_offset_rad, count)
        << robot.actuators[i].name;
    EXPECT_EQ(rig.drives()->objects(i).homing_method, cia402::kHomingOnCurrentPosition);
    EXPECT_EQ(rig.drives()->objects(i).mode, cia402::kModeCyclicSyncTorque);  // back for the loop
  }
  EXPECT_NEAR(s.position_rad[1], 0.0, 1e-6);  // not homed by its drive: as before
  // It may be enabled, and it tracks on the homed frame.
  hal::JointVector q{};
  q[kPan] = 0.3;
  q[kWrist] = -0.1;
  loop.enableAt(q, 2.0);
  EXPECT_NEAR(loop.last().position_rad[kPan], 0.3, 0.01);
  EXPECT_NEAR(rig.plant().truePositionRad(kPan), 0.05, 0.01);  // 0.3 - the 0.25 offset
}

TEST(CanDriveHoming, AHomingErrorStopsTheStartUpNamingTheJoint) {
  // Method 1 (negative limit switch and index pulse): the emulated drive has
  // no switch to home on and reports a homing error, as a real one would.
  const hal::RobotConfig robot = ur5WithDriveHoming(1);
  sim::VirtualCanRig rig(robot, loadCanConfig(configPath("ur5.yaml"), robot));
  try {
    rig.hardware().start();
    FAIL() << "start() returned";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("shoulder_pan"), std::string::npos) << what;
    EXPECT_NE(what.find("homing error"), std::string::npos) << what;
  }
  EXPECT_FALSE(rig.hardware().referencedAtStart(1));
}

}  // namespace
}  // namespace skillsynth::can::bench
