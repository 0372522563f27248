// Each injected fault reaches FAULT within its configured number of cycles,
// names the drive (or frame) in the backend's report, and stops the drives:
// quick stop (controlword 0x02) to every drive from the faulting cycle on.
// A controller that dies stops the arm through the drives' consumer heartbeat.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "can_bench.hpp"
#include "skillsynth/can/cia402.hpp"

namespace skillsynth::can::bench {
namespace {

using cia402::DriveState;

bool allStopped(sim::DriveEmulator& d, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (d.driveState(i) == DriveState::kOperationEnabled) {
      return false;
    }
  }
  return true;
}

TEST(CanFaults, DroppedTpdosReachFaultAfterTheFeedbackTimeout) {
  CanBench b("ur5.yaml");
  b.enableHere();
  const std::size_t wrist_2 = b.actuator("wrist_2");
  b.rig->drives()->dropTpdos(wrist_2, true);
  // The first read after the injection still finds the TPDO1 answered to the
  // previous cycle's SYNC; feedback_timeout_cycles = 3 reads without one
  // later the backend reports the fault and the supervisor takes it.
  // Each read without it is a lost frame of wrist_2 alone (its status
  // no_data): the controller faults after lost_frame_tolerance of them, or
  // the backend gives the drive up after feedback_timeout_cycles (its status
  // device_error), whichever comes first; either way wrist_2 is named.
  const int cycles = b.cyclesToFault(20);
  EXPECT_EQ(cycles, 1 + std::min(static_cast<int>(b.config.cia402.feedback_timeout_cycles),
                                 static_cast<int>(b.robot.safety.lost_frame_tolerance) + 1));
  EXPECT_EQ(b.loop->status().fault_joint, wrist_2);
  b.loop->cycle();  // the backend's own timeout, if the controller was first
  const std::string report = b.rig->backend().faultReport();
  EXPECT_NE(report.find("wrist_2 (node 5): feedback timeout"), std::string::npos) << report;
  EXPECT_EQ(b.rig->backend().cia402()->faultedActuator(), static_cast<int>(wrist_2));
  b.loop->cycle();  // the quick stop goes out with the next send and acts on its SYNC
  b.loop->cycle();
  EXPECT_TRUE(allStopped(*b.rig->drives(), b.robot.actuators.size()));
}

TEST(CanFaults, EmergencyReachesFaultInTheNextCycle) {
  CanBench b("ur5.yaml");
  b.enableHere();
  b.rig->drives()->injectEmergency(b.actuator("elbow"),
                                   0x2310);  // CiA 402: continuous over-current
  EXPECT_EQ(b.cyclesToFault(5), 1);
  const std::string report = b.rig->backend().faultReport();
  EXPECT_NE(report.find("elbow (node 3): emergency (EMCY) 0x2310"), std::string::npos) << report;
  b.loop->cycle();
  b.loop->cycle();
  EXPECT_TRUE(allStopped(*b.rig->drives(), b.robot.actuators.size()));
  EXPECT_EQ(b.rig->drives()->driveState(b.actuator("elbow")), DriveState::kFault);
}

TEST(CanFaults, BusOffReachesFaultInTheNextCycleAndNamesTheDrivesOnThatBus) {
  CanBench b("ur5.yaml");
  b.enableHere();
  b.rig->drives()->injectBusOff(1);  // arm_b: the wrists
  EXPECT_EQ(b.cyclesToFault(5), 1);
  const std::string report = b.rig->backend().faultReport();
  EXPECT_NE(report.find("wrist_1 (node 4): bus-off"), std::string::npos) << report;
  EXPECT_EQ(report.find("elbow"), std::string::npos) << report;
  b.loop->cycle();
  b.loop->cycle();
  // arm_a's drives took the quick stop; arm_b's lost the bus and stopped themselves.
  EXPECT_TRUE(allStopped(*b.rig->drives(), b.robot.actuators.size()));
}

TEST(CanFaults, ADeadControllerStopsEveryDriveWithinTheConsumerHeartbeatTime) {
  CanBench b("ur5.yaml");
  b.enableHere();
  sim::DriveEmulator& drives = *b.rig->drives();
  ASSERT_EQ(drives.counters().heartbeat_losses, 0U);
  ASSERT_FALSE(allStopped(drives, b.robot.actuators.size()));
  // The process dies: no SYNC, no heartbeat, no last frame. Time passes at
  // the drives in 1 ms steps.
  const auto limit_ms = static_cast<int>(b.config.cia402.consumer_heartbeat_s * 1000.0);
  int stopped_after_ms = -1;
  for (int ms = 1; ms <= 200 && stopped_after_ms < 0; ++ms) {
    drives.advanceTime(1'000'000);
    if (allStopped(drives, b.robot.actuators.size())) {
      stopped_after_ms = ms;
    }
  }
  // The last heartbeat went out up to 20 ms (10 cycles) before the death;
  // the drives stop 50 ms after it, so within (30, 50] ms of the last cycle.
  EXPECT_GT(stopped_after_ms, limit_ms - 20 - 1);
  EXPECT_LE(stopped_after_ms, limit_ms + 1);
  EXPECT_EQ(drives.counters().heartbeat_losses, 1U);
  EXPECT_EQ(drives.driveState(0), DriveState::kSwitchOnDisabled);  // quick stop, then off
}

TEST(CanFaults, PackedHandFeedbackFrameLostNamesItsJoints) {
  CanBench b("gifu_hand.yaml");
  hal::JointVector base{};
  for (std::size_t i = 0; i < b.robot.actuators.size(); ++i) {
    base[i] = 0.1;
  }
  b.loop->enableAt(base, 1.0);
  b.rig->hand()->dropFeedback(2, true);  // joints 8..11
  // As with TPDOs: one read still finds the frame of the previous cycle.
  EXPECT_EQ(b.cyclesToFault(20),
            1 + std::min(static_cast<int>(b.config.packed.feedback_timeout_cycles),
                         static_cast<int>(b.robot.safety.lost_frame_tolerance) + 1));
  // The controller names a joint of that frame, not joint 0.
  EXPECT_GE(b.loop->status().fault_joint, 8U);
  EXPECT_LE(b.loop->status().fault_joint, 11U);
  b.loop->cycle();
  const std::string report = b.rig->backend().faultReport();
  EXPECT_NE(report.find("feedback frame 0x312"), std::string::npos) << report;
  EXPECT_NE(report.find(b.robot.actuators[8].name), std::string::npos) << report;
  EXPECT_NE(report.find(b.robot.actuators[11].name), std::string::npos) << report;
}

TEST(CanFaults, PackedHandBusOffReachesFaultInTheNextCycle) {
  CanBench b("gifu_hand.yaml");
  hal::JointVector base{};
  for (std::size_t i = 0; i < b.robot.actuators.size(); ++i) {
    base[i] = 0.1;
  }
  b.loop->enableAt(base, 1.0);
  VirtualCanNetwork& net = b.rig->network(0);
  b.rig->hand()->injectBusOff([&net] { net.injectBusOff(); });
  EXPECT_EQ(b.cyclesToFault(5), 1);
  EXPECT_NE(b.rig->backend().faultReport().find("bus-off"), std::string::npos);
}

}  // namespace
}  // namespace skillsynth::can::bench
