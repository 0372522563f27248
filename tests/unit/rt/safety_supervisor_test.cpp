#include "skillsynth/rt/safety_supervisor.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string>

namespace skillsynth::rt {
namespace {

SafetySupervisor inState(SafetyState target) {
  SafetySupervisor s;
  if (target == SafetyState::kInit) {
    return s;
  }
  s.sensorsValid();
  switch (target) {
    case SafetyState::kEnabled:
      s.applyCommand(CommandKind::kEnable);
      break;
    case SafetyState::kHold:
      s.applyCommand(CommandKind::kEnable);
      s.applyCommand(CommandKind::kHold);
      break;
    case SafetyState::kFault:
      s.raiseFault(FaultCode::kPositionLimit, 3);
      break;
    case SafetyState::kEstop:
      s.applyCommand(CommandKind::kEstop);
      break;
    case SafetyState::kHoming:
      s.applyCommand(CommandKind::kHome);
      break;
    default:
      break;
  }
  EXPECT_EQ(s.state(), target);
  return s;
}

struct Transition {
  SafetyState from;
  CommandKind command;
  SafetyState to;  // == from: refused
};

constexpr SafetyState kI = SafetyState::kInit;
constexpr SafetyState kD = SafetyState::kDisabled;
constexpr SafetyState kE = SafetyState::kEnabled;
constexpr SafetyState kH = SafetyState::kHold;
constexpr SafetyState kF = SafetyState::kFault;
constexpr SafetyState kX = SafetyState::kEstop;
constexpr SafetyState kM = SafetyState::kHoming;
constexpr CommandKind kHome = CommandKind::kHome;

// Every command in every state: 7 x 6 = 42 rows.
constexpr std::array<Transition, 42> kTable{{
    {kI, CommandKind::kEnable, kI}, {kI, CommandKind::kDisable, kI}, {kI, CommandKind::kHold, kI},
    {kI, CommandKind::kEstop, kX},  {kI, CommandKind::kReset, kI},   {kI, kHome, kI},  //
    {kD, CommandKind::kEnable, kE}, {kD, CommandKind::kDisable, kD}, {kD, CommandKind::kHold, kD},
    {kD, CommandKind::kEstop, kX},  {kD, CommandKind::kReset, kD},   {kD, kHome, kM},  //
    {kE, CommandKind::kEnable, kE}, {kE, CommandKind::kDisable, kD}, {kE, CommandKind::kHold, kH},
    {kE, CommandKind::kEstop, kX},  {kE, CommandKind::kReset, kE},   {kE, kHome, kE},  //
    {kH, CommandKind::kEnable, kE}, {kH, CommandKind::kDisable, kD}, {kH, CommandKind::kHold, kH},
    {kH, CommandKind::kEstop, kX},  {kH, CommandKind::kReset, kH},   {kH, kHome, kH},  //
    {kF, CommandKind::kEnable, kF}, {kF, CommandKind::kDisable, kF}, {kF, CommandKind::kHold, kF},
    {kF, CommandKind::kEstop, kX},  {kF, CommandKind::kReset, kD},   {kF, kHome, kF},  //
    {kX, CommandKind::kEnable, kX}, {kX, CommandKind::kDisable, kX}, {kX, CommandKind::kHold, kX},
    {kX, CommandKind::kEstop, kX},  {kX, CommandKind::kReset, kD},   {kX, kHome, kX},  //
    {kM, CommandKind::kEnable, kM}, {kM, CommandKind::kDisable, kD}, {kM, CommandKind::kHold, kM},
    {kM, CommandKind::kEstop, kX},  {kM, CommandKind::kReset, kM},   {kM, kHome, kM},
}};

class CommandTransitionTest : public ::testing::TestWithParam<Transition> {};

TEST_P(CommandTransitionTest, FollowsTheTable) {
  const Transition t = GetParam();
  SafetySupervisor s = inState(t.from);
  const bool changed = s.applyCommand(t.command);
  EXPECT_EQ(s.state(), t.to);
  EXPECT_EQ(changed, t.to != t.from);
  EXPECT_EQ(s.outputsActive(), t.to == kE || t.to == kH || t.to == kM);
}

std::string transitionName(const ::testing::TestParamInfo<Transition>& param_info) {
  static constexpr std::array<const char*, 6> kNames{"enable", "disable", "hold",
                                                     "estop",  "reset",   "home"};
  return "in_" + std::string(toString(param_info.param.from)) + "_" +
         kNames[static_cast<std::size_t>(param_info.param.command)];
}

std::string stateName(const ::testing::TestParamInfo<SafetyState>& param_info) {
  return "in_" + std::string(toString(param_info.param));
}

INSTANTIATE_TEST_SUITE_P(AllStatesAllCommands, CommandTransitionTest, ::testing::ValuesIn(kTable),
                         transitionName);

class EventTransitionTest : public ::testing::TestWithParam<SafetyState> {};

TEST_P(EventTransitionTest, SensorsValidOnlyLeavesInit) {
  SafetySupervisor s = inState(GetParam());
  s.sensorsValid();
  EXPECT_EQ(s.state(), GetParam() == kI ? kD : GetParam());
}

TEST_P(EventTransitionTest, FaultFromDisabledEnabledHoldHomingOnly) {
  const SafetyState from = GetParam();
  SafetySupervisor s = inState(from);
  const bool changed = s.raiseFault(FaultCode::kEncoderJump, 7);
  const bool expected = from == kD || from == kE || from == kH || from == kM;
  EXPECT_EQ(changed, expected);
  EXPECT_EQ(s.state(), expected ? kF : from);
  if (expected) {
    EXPECT_EQ(s.fault(), FaultCode::kEncoderJump);
    EXPECT_EQ(s.faultJoint(), 7U);
  }
}

TEST_P(EventTransitionTest, HoldRequestOnlyFromEnabled) {
  const SafetyState from = GetParam();
  SafetySupervisor s = inState(from);
  const std::uint64_t epoch = s.holdEpoch();
  EXPECT_EQ(s.requestHold(), from == kE);
  EXPECT_EQ(s.state(), from == kE ? kH : from);
  EXPECT_EQ(s.holdEpoch(), from == kE ? epoch + 1 : epoch);
}

TEST_P(EventTransitionTest, HomingFinishedOnlyLeavesHoming) {
  const SafetyState from = GetParam();
  SafetySupervisor s = inState(from);
  EXPECT_EQ(s.homingFinished(), from == kM);
  EXPECT_EQ(s.state(), from == kM ? kD : from);
}

INSTANTIATE_TEST_SUITE_P(AllStates, EventTransitionTest,
                         ::testing::Values(kI, kD, kE, kH, kF, kX, kM), stateName);

TEST(SafetySupervisorTest, StartsInInitWithZeroOutputs) {
  const SafetySupervisor s;
  EXPECT_EQ(s.state(), kI);
  EXPECT_EQ(s.fault(), FaultCode::kNone);
  EXPECT_FALSE(s.outputsActive());
}

TEST(SafetySupervisorTest, FirstFaultIsLatchedUntilReset) {
  SafetySupervisor s = inState(kE);
  EXPECT_TRUE(s.raiseFault(FaultCode::kVelocityLimit, 2));
  EXPECT_FALSE(s.raiseFault(FaultCode::kEncoderJump, 5));
  EXPECT_EQ(s.fault(), FaultCode::kVelocityLimit);
  EXPECT_EQ(s.faultJoint(), 2U);
  EXPECT_FALSE(s.applyCommand(CommandKind::kEnable));
  EXPECT_EQ(s.state(), kF);
  EXPECT_TRUE(s.applyCommand(CommandKind::kReset));
  EXPECT_EQ(s.state(), kD);
  EXPECT_EQ(s.fault(), FaultCode::kNone);
  EXPECT_EQ(s.faultJoint(), 0U);
}

TEST(SafetySupervisorTest, EstopRecordsItsCodeAndOverridesAFault) {
  SafetySupervisor s = inState(kF);
  EXPECT_TRUE(s.applyCommand(CommandKind::kEstop));
  EXPECT_EQ(s.state(), kX);
  EXPECT_EQ(s.fault(), FaultCode::kEstopCommand);
  EXPECT_FALSE(s.raiseFault(FaultCode::kHalError, 0));  // ESTOP stays ESTOP
  EXPECT_EQ(s.fault(), FaultCode::kEstopCommand);
}

TEST(SafetySupervisorTest, NoneIsNotAFault) {
  SafetySupervisor s = inState(kE);
  EXPECT_FALSE(s.raiseFault(FaultCode::kNone, 0));
  EXPECT_EQ(s.state(), kE);
}

TEST(SafetySupervisorTest, EveryEnableIsANewEpoch) {
  SafetySupervisor s = inState(kD);
  EXPECT_EQ(s.enableEpoch(), 0U);
  s.applyCommand(CommandKind::kEnable);
  s.applyCommand(CommandKind::kHold);
  s.applyCommand(CommandKind::kEnable);  // HOLD -> ENABLED between two cycles
  EXPECT_EQ(s.enableEpoch(), 2U);
  s.applyCommand(CommandKind::kEnable);  // refused: no new epoch
  EXPECT_EQ(s.enableEpoch(), 2U);
}

TEST(SafetySupervisorTest, ResetBeforeAnyValidReadReturnsToInit) {
  SafetySupervisor s;
  s.applyCommand(CommandKind::kEstop);
  EXPECT_TRUE(s.applyCommand(CommandKind::kReset));
  EXPECT_EQ(s.state(), kI);
  EXPECT_FALSE(s.applyCommand(CommandKind::kEnable));
}

}  // namespace
}  // namespace skillsynth::rt
