// skillsynth-drive-sim's scripted faults: NAME@SECONDS resolved against the
// UR5's and the Gifu Hand's descriptions, every malformed form refused with
// the option and text named, and the schedule firing each fault once, in
// time order, whatever order the command line gave.

#include "skillsynth/can/sim/fault_schedule.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "skillsynth/can/can_config_loader.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"
#include "test_dirs.hpp"

namespace skillsynth::can::sim {
namespace {

struct Description {
  hal::RobotConfig robot;
  CanConfig config;
};

Description load(const std::string& name) {
  const std::string path = std::string(test::sourceDir()) + "/config/" + name;
  Description d;
  d.robot = hal::loadRobotConfig(path);
  d.config = loadCanConfig(path, d.robot);
  return d;
}

std::string refusal(FaultKind kind, const std::string& text, const Description& d) {
  try {
    (void)parseScheduledFault(kind, text, d.robot, d.config);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(FaultSchedule, ResolvesDriveAndBusNamesOfTheUr5) {
  const Description ur5 = load("ur5.yaml");
  const ScheduledFault emcy =
      parseScheduledFault(FaultKind::kEmergency, "elbow@8", ur5.robot, ur5.config);
  EXPECT_EQ(emcy.kind, FaultKind::kEmergency);
  EXPECT_EQ(emcy.target, "elbow");
  EXPECT_EQ(emcy.index, 2U);  // shoulder_pan, shoulder_lift, elbow
  EXPECT_DOUBLE_EQ(emcy.at_s, 8.0);
  const ScheduledFault off =
      parseScheduledFault(FaultKind::kBusOff, "arm_b@2.5", ur5.robot, ur5.config);
  EXPECT_EQ(off.index, 1U);
  EXPECT_DOUBLE_EQ(off.at_s, 2.5);
  EXPECT_DOUBLE_EQ(
      parseScheduledFault(FaultKind::kDropTpdo, "wrist_3@0", ur5.robot, ur5.config).at_s, 0.0);
}

TEST(FaultSchedule, RefusesMalformedTextNamingTheOption) {
  const Description ur5 = load("ur5.yaml");
  for (const char* text :
       {"elbow", "@3", "elbow@", "elbow@-1", "elbow@3x", "elbow@nan", "elbow@inf", "elbow@1e999"}) {
    EXPECT_EQ(refusal(FaultKind::kEmergency, text, ur5),
              "--emcy " + std::string(text) + ": expected NAME@SECONDS");
  }
  EXPECT_EQ(refusal(FaultKind::kDropTpdo, "nosuchjoint@1", ur5),
            "--drop-tpdo nosuchjoint@1: no such CiA 402 actuator");
  // A drive name is no bus, and a bus name no drive.
  EXPECT_EQ(refusal(FaultKind::kBusOff, "elbow@1", ur5), "--bus-off elbow@1: no such bus");
  EXPECT_EQ(refusal(FaultKind::kEmergency, "arm_a@1", ur5),
            "--emcy arm_a@1: no such CiA 402 actuator");
}

TEST(FaultSchedule, APackedFrameHandTakesBusOffButNoDriveFault) {
  const Description gifu = load("gifu_hand.yaml");
  ASSERT_FALSE(gifu.config.has_cia402);
  const std::string joint = gifu.robot.actuators.front().name;
  EXPECT_EQ(refusal(FaultKind::kDropTpdo, joint + "@1", gifu),
            "--drop-tpdo " + joint + "@1: no such CiA 402 actuator");
  EXPECT_EQ(parseScheduledFault(FaultKind::kBusOff, "hand@4", gifu.robot, gifu.config).index, 0U);
}

TEST(FaultSchedule, FiresEachFaultOnceEarliestFirst) {
  FaultSchedule schedule;
  const auto fault = [](FaultKind kind, const char* target, double at_s) {
    ScheduledFault f;
    f.kind = kind;
    f.target = target;
    f.at_s = at_s;
    return f;
  };
  schedule.add(fault(FaultKind::kDropTpdo, "elbow", 8.0));
  schedule.add(fault(FaultKind::kEmergency, "wrist_1", 3.0));
  schedule.add(fault(FaultKind::kBusOff, "arm_a", 8.0));
  schedule.add(fault(FaultKind::kEmergency, "wrist_2", 1.0));
  std::vector<std::string> fired;
  const auto record = [&](const ScheduledFault& f) { fired.push_back(f.target); };

  schedule.fireDue(0.5, record);
  EXPECT_TRUE(fired.empty());
  schedule.fireDue(3.0, record);  // due at exactly its instant
  EXPECT_EQ(fired, (std::vector<std::string>{"wrist_2", "wrist_1"}));
  EXPECT_EQ(schedule.pending(), 2U);
  schedule.fireDue(3.5, record);
  EXPECT_EQ(fired.size(), 2U);
  // Two at the same instant keep the command line's order.
  schedule.fireDue(100.0, record);
  EXPECT_EQ(fired, (std::vector<std::string>{"wrist_2", "wrist_1", "elbow", "arm_a"}));
  schedule.fireDue(200.0, record);
  EXPECT_EQ(fired.size(), 4U);
  EXPECT_EQ(schedule.pending(), 0U);
}

TEST(FaultSchedule, OptionNamesAreTheCommandLines) {
  EXPECT_EQ(optionName(FaultKind::kDropTpdo), "drop-tpdo");
  EXPECT_EQ(optionName(FaultKind::kEmergency), "emcy");
  EXPECT_EQ(optionName(FaultKind::kBusOff), "bus-off");
}

}  // namespace
}  // namespace skillsynth::can::sim
