// The CiA 402 state machine: statusword coding of every state, the drive
// side's transitions, and the controller's commands reaching OPERATION
// ENABLED from every state within a bounded number of exchanges.

#include "skillsynth/can/cia402.hpp"

#include <gtest/gtest.h>

namespace skillsynth::can::cia402 {
namespace {

// Puts a drive machine into `target` through legal transitions.
DriveStateMachine machineIn(DriveState target) {
  DriveStateMachine m;
  if (target == DriveState::kNotReadyToSwitchOn) {
    return m;
  }
  m.initialised();
  switch (target) {
    case DriveState::kSwitchOnDisabled:
      break;
    case DriveState::kReadyToSwitchOn:
      m.applyControlword(kCwShutdown);
      break;
    case DriveState::kSwitchedOn:
      m.applyControlword(kCwShutdown);
      m.applyControlword(kCwSwitchOn);
      break;
    case DriveState::kOperationEnabled:
      m.applyControlword(kCwShutdown);
      m.applyControlword(kCwSwitchOn);
      m.applyControlword(kCwEnableOperation);
      break;
    case DriveState::kQuickStopActive:
      m.applyControlword(kCwShutdown);
      m.applyControlword(kCwSwitchOn);
      m.applyControlword(kCwEnableOperation);
      m.applyControlword(kCwQuickStop);
      break;
    case DriveState::kFaultReactionActive:
      m.fault();
      break;
    case DriveState::kFault:
      m.fault();
      m.settle();
      break;
    default:
      break;
  }
  EXPECT_EQ(m.state(), target);
  return m;
}

TEST(Cia402Statusword, EveryStateRoundTrips) {
  for (const DriveState s : kAllDriveStates) {
    EXPECT_EQ(stateFromStatusword(statuswordFor(s)), s) << toString(s);
  }
}

TEST(Cia402Statusword, KnownCodesWithOtherBitsSet) {
  // Bits 4 (voltage enabled), 7 (warning), 8-15 (manufacturer, target reached ...) are ignored.
  EXPECT_EQ(stateFromStatusword(0x0237), DriveState::kOperationEnabled);
  EXPECT_EQ(stateFromStatusword(0x1637), DriveState::kOperationEnabled);
  EXPECT_EQ(stateFromStatusword(0x0250), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(stateFromStatusword(0x0231), DriveState::kReadyToSwitchOn);
  EXPECT_EQ(stateFromStatusword(0x0233), DriveState::kSwitchedOn);
  EXPECT_EQ(stateFromStatusword(0x0217), DriveState::kQuickStopActive);
  EXPECT_EQ(stateFromStatusword(0x021F), DriveState::kFaultReactionActive);
  EXPECT_EQ(stateFromStatusword(0x0218), DriveState::kFault);
  EXPECT_EQ(stateFromStatusword(0x0000), DriveState::kNotReadyToSwitchOn);
  EXPECT_EQ(stateFromStatusword(0x0001), DriveState::kUnknown);  // ready bit without qs bit 5
}

TEST(Cia402Drive, TransitionsOfTable) {
  struct Case {
    DriveState from;
    std::uint16_t cw;
    DriveState to;
  };
  const Case cases[] = {
      {DriveState::kSwitchOnDisabled, kCwShutdown, DriveState::kReadyToSwitchOn},          // 2
      {DriveState::kReadyToSwitchOn, kCwSwitchOn, DriveState::kSwitchedOn},                // 3
      {DriveState::kSwitchedOn, kCwEnableOperation, DriveState::kOperationEnabled},        // 4
      {DriveState::kOperationEnabled, kCwDisableOperation, DriveState::kSwitchedOn},       // 5
      {DriveState::kSwitchedOn, kCwShutdown, DriveState::kReadyToSwitchOn},                // 6
      {DriveState::kReadyToSwitchOn, kCwDisableVoltage, DriveState::kSwitchOnDisabled},    // 7
      {DriveState::kOperationEnabled, kCwShutdown, DriveState::kReadyToSwitchOn},          // 8
      {DriveState::kOperationEnabled, kCwDisableVoltage, DriveState::kSwitchOnDisabled},   // 9
      {DriveState::kSwitchedOn, kCwQuickStop, DriveState::kSwitchOnDisabled},              // 10
      {DriveState::kOperationEnabled, kCwQuickStop, DriveState::kQuickStopActive},         // 11
      {DriveState::kQuickStopActive, kCwDisableVoltage, DriveState::kSwitchOnDisabled},    // 12
      {DriveState::kQuickStopActive, kCwEnableOperation, DriveState::kOperationEnabled},   // 16
      {DriveState::kSwitchOnDisabled, kCwEnableOperation, DriveState::kSwitchOnDisabled},  // none
      {DriveState::kFault, kCwShutdown, DriveState::kFault},  // only the reset leaves FAULT
  };
  for (const Case& c : cases) {
    DriveStateMachine m = machineIn(c.from);
    m.applyControlword(c.cw);
    EXPECT_EQ(m.state(), c.to) << toString(c.from) << " + 0x" << std::hex << c.cw;
  }
}

TEST(Cia402Drive, FaultResetActsOnTheRisingEdgeOnly) {
  DriveStateMachine m = machineIn(DriveState::kFault);
  m.applyControlword(kCwFaultReset);
  EXPECT_EQ(m.state(), DriveState::kSwitchOnDisabled);  // 15
  m = machineIn(DriveState::kFault);
  m.applyControlword(kCwFaultReset);  // edge consumed
  m.fault();
  m.settle();
  m.applyControlword(kCwFaultReset);  // still high: no edge
  EXPECT_EQ(m.state(), DriveState::kFault);
  m.applyControlword(kCwDisableVoltage);
  m.applyControlword(kCwFaultReset);
  EXPECT_EQ(m.state(), DriveState::kSwitchOnDisabled);
}

TEST(Cia402Drive, FaultFromEveryStateAndTorqueOnlyWhenEnabled) {
  for (const DriveState s : kAllDriveStates) {
    DriveStateMachine m = machineIn(s);
    EXPECT_EQ(m.torqueEnabled(), s == DriveState::kOperationEnabled) << toString(s);
    m.fault();
    m.settle();
    EXPECT_EQ(m.state(), DriveState::kFault) << "from " << toString(s);
    EXPECT_FALSE(m.torqueEnabled());
  }
}

TEST(Cia402Controller, ReachesOperationEnabledFromEveryState) {
  for (const DriveState s : kAllDriveStates) {
    DriveStateMachine m = machineIn(s);
    bool reset_high = false;
    int exchanges = 0;
    for (; exchanges < 10 && m.state() != DriveState::kOperationEnabled; ++exchanges) {
      const std::uint16_t cw = nextControlword(m.state(), true, reset_high);
      reset_high = (cw & kCwFaultReset) != 0;
      m.applyControlword(cw);
      m.settle();  // one SYNC: reactions complete, NOT READY initialises
      m.initialised();
    }
    EXPECT_EQ(m.state(), DriveState::kOperationEnabled) << "from " << toString(s);
    // At most: fault reaction -> fault -> reset -> shutdown -> switch on -> enable.
    EXPECT_LE(exchanges, 5) << "from " << toString(s);
  }
}

TEST(Cia402Controller, DisableLeadsToSwitchOnDisabled) {
  for (const DriveState s : kAllDriveStates) {
    DriveStateMachine m = machineIn(s);
    bool reset_high = false;
    for (int i = 0; i < 6; ++i) {
      const std::uint16_t cw = nextControlword(m.state(), false, reset_high);
      reset_high = (cw & kCwFaultReset) != 0;
      m.applyControlword(cw);
      m.settle();
      m.initialised();
    }
    EXPECT_EQ(m.state(), DriveState::kSwitchOnDisabled) << "from " << toString(s);
  }
}

}  // namespace
}  // namespace skillsynth::can::cia402
