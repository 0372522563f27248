// Referencing at start and by `home` without motion (issue 20): a joint
// without a homing method trusts its counter; an absolute joint takes its
// stored offset when it puts the joint inside its plausibility window, and
// is refused (enable: offset_implausible; home: FAULT naming the joint) when
// it does not; a hard-stop joint ignores a stored offset.
#include <gtest/gtest.h>

#include <cmath>

#include "controller_bench.hpp"

namespace skillsynth::rt::testing {
namespace {

CommandRefusal lastRefusal(const StatusSnapshot& s) {
  return s.commands.total == 0 ? CommandRefusal::kNone
                               : s.commands.at(s.commands.total - 1).refusal;
}

/// a1 has an absolute encoder (limits +-1.5 rad, window 0.05 rad).
hal::RobotConfig absoluteRobot() {
  hal::RobotConfig c = benchRobot();
  c.actuators[1].homing.method = hal::HomingMethod::kAbsolute;
  c.actuators[1].homing.plausibility_rad = 0.05;
  return c;
}

TEST(Referencing, AJointWithoutAHomingMethodIsReferencedAtStart) {
  ControllerBench b;
  b.cycle();
  EXPECT_EQ(b.status().referenced_mask, 0b11U);
  b.command(CommandKind::kEnable);
  EXPECT_EQ(b.state(), SafetyState::kEnabled);
}

TEST(Referencing, AnAbsoluteJointTakesAPlausibleStoredOffset) {
  ControllerBench b(absoluteRobot());
  b.controller().setStoredOffsets({std::nullopt, 0.3});
  b.setPosition(1, 1.0);  // the encoder's own reading
  b.cycle();
  EXPECT_EQ(b.status().referenced_mask, 0b11U);
  EXPECT_NEAR(b.sample().position_rad[1], 1.3, 1e-3);
  EXPECT_DOUBLE_EQ(b.status().reference_offset_rad[1], 0.3);
  b.command(CommandKind::kEnable);
  EXPECT_EQ(b.state(), SafetyState::kEnabled);
}

TEST(Referencing, AnImplausibleStoredOffsetRefusesEnableAndHomeFaultsNamingTheJoint) {
  ControllerBench b(absoluteRobot());
  b.controller().setStoredOffsets({std::nullopt, 0.7});
  b.setPosition(1, 1.0);  // 1.7 rad: beyond 1.5 + 0.05
  b.cycle();
  EXPECT_EQ(b.status().referenced_mask, 0b01U);
  b.command(CommandKind::kEnable);
  EXPECT_EQ(b.state(), SafetyState::kDisabled);
  EXPECT_EQ(lastRefusal(b.status()), CommandRefusal::kOffsetImplausible);
  b.command(CommandKind::kHome);
  EXPECT_EQ(b.state(), SafetyState::kHoming);
  b.cycle();
  EXPECT_EQ(b.state(), SafetyState::kFault);
  EXPECT_EQ(b.status().fault, FaultCode::kHomingOffsetImplausible);
  EXPECT_EQ(b.status().fault_joint, 1U);
  EXPECT_TRUE(b.outputsZero());
}

TEST(Referencing, WithoutAStoredOffsetAnAbsoluteJointIsReferencedByHome) {
  ControllerBench b(absoluteRobot());
  b.setPosition(1, 0.4);
  b.cycle();
  EXPECT_EQ(b.status().referenced_mask, 0b01U);
  b.command(CommandKind::kEnable);
  EXPECT_EQ(lastRefusal(b.status()), CommandRefusal::kNotReferenced);
  b.command(CommandKind::kHome);
  b.cycle();  // the absolute check: no motion
  EXPECT_EQ(b.state(), SafetyState::kDisabled) << toString(b.status().fault);
  EXPECT_EQ(b.status().referenced_mask, 0b11U);
  EXPECT_EQ(b.controller().health(1).homing_phase, HomingPhase::kDone);
  b.command(CommandKind::kEnable);
  EXPECT_EQ(b.state(), SafetyState::kEnabled);
}

TEST(Referencing, AHardStopJointIgnoresAStoredOffset) {
  hal::RobotConfig c = benchRobot();
  c.actuators[0].homing.method = hal::HomingMethod::kHardStop;
  ControllerBench b(c);
  b.controller().setStoredOffsets({0.2, std::nullopt});
  b.cycle();
  EXPECT_EQ(b.status().referenced_mask, 0b10U);  // a0 must be homed on its stop
  EXPECT_DOUBLE_EQ(b.status().reference_offset_rad[0], 0.0);
}

// A joint that neither moves nor shows a current on its stop (no current
// sensor, a dead amplifier) must not be pushed for ever: each homing move has
// a time bound, 1.5 x its distance at speed_rad_s + 0.6 s.
TEST(Referencing, AHardStopJointThatNeverShowsItsStopFaultsAfterTheSearchTimeBound) {
  hal::RobotConfig c = benchRobot();
  c.actuators[0].homing.method = hal::HomingMethod::kHardStop;
  const hal::HomingConfig& h = c.actuators[0].homing;
  ControllerBench b(c);
  b.cycle();
  b.command(CommandKind::kHome);
  ASSERT_EQ(b.state(), SafetyState::kHoming);
  const auto bound = [&](double distance_rad) {
    return static_cast<int>(std::ceil((1.5 * distance_rad / h.speed_rad_s + 0.6) / 0.002));
  };
  const int total = bound(h.clearance_rad) + bound(h.max_travel_rad);
  b.cycles(total - 20);  // the frames never move and the current reads 0 A
  EXPECT_EQ(b.state(), SafetyState::kHoming);
  b.cycles(40);
  EXPECT_EQ(b.state(), SafetyState::kFault);
  EXPECT_EQ(b.status().fault, FaultCode::kHomingNoStop);
  EXPECT_EQ(b.status().fault_joint, 0U);
  EXPECT_TRUE(b.outputsZero());
}

}  // namespace
}  // namespace skillsynth::rt::testing
