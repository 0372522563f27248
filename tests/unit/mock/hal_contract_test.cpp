// The mock keeps the hardware contract (hal/cyclic_io.hpp,
// hal/device_control.hpp): a status per actuator in every read, the declared
// safe output at start, stop and on a rejected frame, and the failures a real
// backend shows (lost frames, device errors, failed reads and writes).
#include <gtest/gtest.h>

#include "skillsynth/hal/conversions.hpp"
#include "skillsynth/hal/mock/mock_hardware.hpp"
#include "test_plant.hpp"

namespace skillsynth::hal::mock {
namespace {

using test::freeConfig;
using test::runCycles;

TEST(MockContract, EveryReadCarriesAStatusPerActuator) {
  MockHardware mock(freeConfig(3), MockOptions{});
  mock.start();
  SensorFrame frame;
  for (std::size_t i = 0; i < 3; ++i) {
    frame.status[i] = ActuatorStatus::kDeviceError;  // must be overwritten
  }
  ASSERT_EQ(mock.readFromRt(frame), HalStatus::kOk);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(frame.status[i], ActuatorStatus::kOk) << i;
  }
}

TEST(MockContract, LostFramesRepeatTheLastValuesForThatActuatorOnly) {
  const RobotConfig config = freeConfig(2);
  MockHardware mock(config, MockOptions{});
  mock.start();
  const SensorFrame before = runCycles(mock, 2.0, 20);
  mock.injectLostFrames(1, 3);
  OutputFrame out;
  out.actuator_count = 2;
  out.output[0] = 2.0;
  out.output[1] = 2.0;
  for (int k = 0; k < 3; ++k) {  // one write and one read per cycle, as the loop does
    ASSERT_EQ(mock.writeFromRt(out), HalStatus::kOk);
    SensorFrame f;
    ASSERT_EQ(mock.readFromRt(f), HalStatus::kOk);
    EXPECT_EQ(f.status[0], ActuatorStatus::kOk);
    EXPECT_EQ(f.status[1], ActuatorStatus::kNoData);
    EXPECT_EQ(f.encoder_counts[1], before.encoder_counts[1]) << "stale value, cycle " << k;
    EXPECT_NE(f.encoder_counts[0], before.encoder_counts[0]);  // the other one lives
  }
  ASSERT_EQ(mock.writeFromRt(out), HalStatus::kOk);
  SensorFrame after;
  ASSERT_EQ(mock.readFromRt(after), HalStatus::kOk);
  EXPECT_EQ(after.status[1], ActuatorStatus::kOk);
  EXPECT_EQ(after.encoder_counts[1],
            countsFromJointRad(config.actuators[1].encoder, mock.truePositionRad(1)));
}

TEST(MockContract, DeviceErrorAndSaturationAreNamedPerActuator) {
  MockHardware mock(freeConfig(3), MockOptions{});
  mock.start();
  mock.injectDeviceError(2);
  mock.injectAdcSaturation(1);
  const SensorFrame f = runCycles(mock, 0.0, 1);
  EXPECT_EQ(f.status[0], ActuatorStatus::kOk);
  EXPECT_EQ(f.status[1], ActuatorStatus::kSaturated);
  EXPECT_EQ(f.status[2], ActuatorStatus::kDeviceError);
  mock.clearFaults();
  const SensorFrame g = runCycles(mock, 0.0, 1);
  EXPECT_EQ(g.status[1], ActuatorStatus::kOk);
  EXPECT_EQ(g.status[2], ActuatorStatus::kOk);
}

TEST(MockContract, ReadAndWriteErrorsLastTheInjectedNumberOfCalls) {
  MockHardware mock(freeConfig(), MockOptions{});
  mock.start();
  mock.injectReadError(HalStatus::kTimeout, 2);
  SensorFrame frame;
  EXPECT_EQ(mock.readFromRt(frame), HalStatus::kTimeout);
  EXPECT_EQ(mock.readFromRt(frame), HalStatus::kTimeout);
  EXPECT_EQ(mock.readFromRt(frame), HalStatus::kOk);
  mock.injectWriteError(1);
  OutputFrame out;
  out.actuator_count = 1;
  out.output[0] = 1.5;
  EXPECT_EQ(mock.writeFromRt(out), HalStatus::kDeviceError);
  EXPECT_EQ(mock.appliedOutput(0), 1.5);  // a failed acknowledgement, the output still applied
  EXPECT_EQ(mock.writeFromRt(out), HalStatus::kOk);
}

TEST(MockContract, CurrentOffsetShowsInTheMeasuredCurrent) {
  const RobotConfig config = freeConfig();
  MockHardware mock(config, MockOptions{});
  mock.start();
  mock.injectCurrentOffset(0, 0.3);
  const SensorFrame f = runCycles(mock, 0.0, 1);
  EXPECT_NEAR(currentFromAdcCode(config.actuators[0].adc, f.adc_codes[0]) - mock.trueCurrentA(0),
              0.3, 0.01);
}

TEST(MockContract, SafeOutputIsDeclaredAndAppliedAtStartStopAndOnABadFrame) {
  MockOptions options;
  options.safe_output[0] = 0.25;
  MockHardware mock(freeConfig(), options);
  EXPECT_EQ(mock.safeOutput(0), 0.25);
  mock.start();
  EXPECT_EQ(mock.appliedOutput(0), 0.25);
  OutputFrame out;
  out.actuator_count = 1;
  out.output[0] = 2.0;
  ASSERT_EQ(mock.writeFromRt(out), HalStatus::kOk);
  EXPECT_EQ(mock.appliedOutput(0), 2.0);
  out.actuator_count = 2;  // wrong count: rejected, the safe output applies
  EXPECT_EQ(mock.writeFromRt(out), HalStatus::kDeviceError);
  EXPECT_EQ(mock.appliedOutput(0), 0.25);
  out.actuator_count = 1;
  ASSERT_EQ(mock.writeFromRt(out), HalStatus::kOk);
  mock.stop();
  EXPECT_EQ(mock.appliedOutput(0), 0.25);
  EXPECT_EQ(mock.writeFromRt(out), HalStatus::kNotStarted);
}

TEST(MockContract, DefaultSafeOutputIsZeroAndTheDeviceControlDefaultsDoNothing) {
  MockHardware mock(freeConfig(), MockOptions{});
  HardwareInterface& hw = mock;
  EXPECT_EQ(hw.safeOutput(0), 0.0);
  hw.start();
  EXPECT_EQ(hw.enableDrives(), HalStatus::kOk);
  EXPECT_EQ(hw.releaseBrakes(), HalStatus::kOk);
  EXPECT_EQ(hw.quickStop(), HalStatus::kOk);
  hw.disableDrives();
  hw.engageBrakes();
  hw.stop();
}

}  // namespace
}  // namespace skillsynth::hal::mock
