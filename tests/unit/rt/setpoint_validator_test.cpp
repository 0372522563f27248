#include "skillsynth/rt/setpoint_validator.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

namespace skillsynth::rt {
namespace {

hal::RobotConfig threeJoints() {
  hal::RobotConfig config;
  config.name = "test";
  config.actuators.resize(3);
  for (std::size_t i = 0; i < 3; ++i) {
    config.actuators[i].limits.position_min_rad = -1.0 - static_cast<double>(i);
    config.actuators[i].limits.position_max_rad = 1.0 + static_cast<double>(i);
    config.actuators[i].limits.velocity_max_rad_s = 2.0;
  }
  return config;
}

Setpoint validSetpoint() {
  Setpoint sp;
  sp.sequence = 5;
  sp.joint_count = 3;
  sp.position_rad[0] = 0.5;
  sp.position_rad[1] = -1.9;
  sp.position_rad[2] = 2.9;
  sp.velocity_rad_s[2] = -2.0;
  return sp;
}

class SetpointValidatorTest : public ::testing::Test {
 protected:
  SetpointLimits limits_ = setpointLimitsFrom(threeJoints());
};

TEST_F(SetpointValidatorTest, LimitsAreCopiedPerActuator) {
  EXPECT_EQ(limits_.joint_count, 3U);
  EXPECT_DOUBLE_EQ(limits_.position_min_rad[2], -3.0);
  EXPECT_DOUBLE_EQ(limits_.position_max_rad[1], 2.0);
  EXPECT_DOUBLE_EQ(limits_.velocity_max_rad_s[0], 2.0);
}

TEST_F(SetpointValidatorTest, TooManyActuatorsThrows) {
  hal::RobotConfig config;
  config.actuators.resize(hal::kMaxJoints + 1);
  EXPECT_THROW((void)setpointLimitsFrom(config), std::invalid_argument);
}

TEST_F(SetpointValidatorTest, AcceptsValuesOnTheLimits) {
  EXPECT_EQ(validateSetpoint(validSetpoint(), limits_, 4), SetpointVerdict::kOk);
}

TEST_F(SetpointValidatorTest, RejectsWrongJointCount) {
  Setpoint sp = validSetpoint();
  sp.joint_count = 2;
  EXPECT_EQ(validateSetpoint(sp, limits_, 0), SetpointVerdict::kJointCount);
  sp.joint_count = 1000;
  EXPECT_EQ(validateSetpoint(sp, limits_, 0), SetpointVerdict::kJointCount);
}

TEST_F(SetpointValidatorTest, RejectsNonFiniteAndNamesTheJoint) {
  for (int field = 0; field < 3; ++field) {
    Setpoint sp = validSetpoint();
    hal::JointVector& v = field == 0   ? sp.position_rad
                          : field == 1 ? sp.velocity_rad_s
                                       : sp.feedforward_a;
    v[1] = field == 1 ? std::numeric_limits<double>::infinity()
                      : std::numeric_limits<double>::quiet_NaN();
    std::uint32_t joint = 99;
    EXPECT_EQ(validateSetpoint(sp, limits_, 0, &joint), SetpointVerdict::kNotFinite) << field;
    EXPECT_EQ(joint, 1U);
  }
}

TEST_F(SetpointValidatorTest, NonFiniteBeyondJointCountIsIgnored) {
  Setpoint sp = validSetpoint();
  sp.position_rad[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(validateSetpoint(sp, limits_, 0), SetpointVerdict::kOk);
}

TEST_F(SetpointValidatorTest, RejectsPositionOutsideLimits) {
  Setpoint sp = validSetpoint();
  sp.position_rad[2] = 3.0001;
  std::uint32_t joint = 99;
  EXPECT_EQ(validateSetpoint(sp, limits_, 0, &joint), SetpointVerdict::kPositionLimit);
  EXPECT_EQ(joint, 2U);
  sp.position_rad[2] = 0.0;
  sp.position_rad[0] = -1.0001;
  EXPECT_EQ(validateSetpoint(sp, limits_, 0, &joint), SetpointVerdict::kPositionLimit);
  EXPECT_EQ(joint, 0U);
}

TEST_F(SetpointValidatorTest, RejectsVelocityAboveLimit) {
  Setpoint sp = validSetpoint();
  sp.velocity_rad_s[1] = -2.0001;
  std::uint32_t joint = 99;
  EXPECT_EQ(validateSetpoint(sp, limits_, 0, &joint), SetpointVerdict::kVelocityLimit);
  EXPECT_EQ(joint, 1U);
}

TEST_F(SetpointValidatorTest, SequenceMustStrictlyIncrease) {
  Setpoint sp = validSetpoint();
  EXPECT_EQ(validateSetpoint(sp, limits_, 5), SetpointVerdict::kStaleSequence);
  EXPECT_EQ(validateSetpoint(sp, limits_, 6), SetpointVerdict::kStaleSequence);
  sp.sequence = 0;
  EXPECT_EQ(validateSetpoint(sp, limits_, 0), SetpointVerdict::kStaleSequence);
  sp.sequence = 1;
  EXPECT_EQ(validateSetpoint(sp, limits_, 0), SetpointVerdict::kOk);
}

TEST_F(SetpointValidatorTest, HoldModeIgnoresPositionAndVelocityLimits) {
  Setpoint sp = validSetpoint();
  sp.mode = SetpointMode::kHold;
  sp.position_rad[0] = 100.0;
  sp.velocity_rad_s[0] = 100.0;
  EXPECT_EQ(validateSetpoint(sp, limits_, 0), SetpointVerdict::kOk);
  sp.position_rad[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(validateSetpoint(sp, limits_, 0), SetpointVerdict::kNotFinite);
}

TEST_F(SetpointValidatorTest, RejectsUnknownMode) {
  Setpoint sp = validSetpoint();
  sp.mode = static_cast<SetpointMode>(7);
  EXPECT_EQ(validateSetpoint(sp, limits_, 0), SetpointVerdict::kUnknownMode);
}

TEST_F(SetpointValidatorTest, VerdictNames) {
  EXPECT_EQ(toString(SetpointVerdict::kStaleSequence), "stale_sequence");
  EXPECT_EQ(toString(SetpointVerdict::kOk), "ok");
}

}  // namespace
}  // namespace skillsynth::rt
