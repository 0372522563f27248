// Start-up refuses boards that do not match the layout, naming the device,
// subdevice, channel, the actuator and the line of the layout, and leaves no
// board open behind.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "daq_test_support.hpp"
#include "skillsynth/drivers/daq/daq_hardware.hpp"

namespace skillsynth::drivers::daq {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;

class BoardCheckTest : public ::testing::Test {
 protected:
  hal::RobotConfig robot_ = test::gifuRobot();
  DaqConfig config_ = test::gifuDaq(robot_);
  fake::FakeBoardSet boards_ = fake::fakeBoardsFor(config_, robot_);

  // start()'s message, which must fail; every board closed afterwards.
  std::string startError() {
    DaqHardware hw(robot_, config_, boards_.opener(), DaqHardwareOptions{false});
    std::string message;
    try {
      hw.start();
      ADD_FAILURE() << "start() accepted the boards";
    } catch (const std::exception& e) {
      message = e.what();
    }
    for (const auto& b : boards_.boards) {
      EXPECT_FALSE(b->isOpen()) << b->path();
    }
    return message;
  }
};

TEST_F(BoardCheckTest, MatchingBoardsStartAndReportTheirRanges) {
  DaqHardware hw(robot_, config_, boards_.opener(), DaqHardwareOptions{false});
  hw.start();
  EXPECT_EQ(hw.ranges().adc[4].min, -10.0);
  EXPECT_EQ(hw.ranges().adc[4].maxdata, 0xFFFFU);
  EXPECT_EQ(hw.ranges().dac[15].max, 10.0);
  for (const auto& b : boards_.boards) {
    EXPECT_TRUE(b->isOpen());
  }
  hw.stop();
  for (const auto& b : boards_.boards) {
    EXPECT_FALSE(b->isOpen());
  }
}

TEST_F(BoardCheckTest, WrongSubdeviceTypeNamesDeviceSubdeviceChannelAndActuator) {
  boards_.board(0).replaceSubdevice(0, COMEDI_SUBD_AI, 16, 0xFFFF, {{-10.0, 10.0}});
  EXPECT_THAT(startError(),
              MatchesRegex("/dev/comedi0 subdevice 0 channel 0 \\(counter of actuator thumb_j1, "
                           ".*gifu_hand_daq\\.yaml:[0-9]+\\): the subdevice is an analogue input, "
                           "the configuration needs a counter"));
}

TEST_F(BoardCheckTest, TooFewChannelsNamesTheFirstMissingOne) {
  boards_.board(1).replaceSubdevice(0, COMEDI_SUBD_AI, 8, 0xFFFF, {{-10.0, 10.0}});
  EXPECT_THAT(startError(), HasSubstr("/dev/comedi1 subdevice 0 channel 8 (A/D of actuator "
                                      "middle_prox"));
  EXPECT_THAT(startError(), HasSubstr("no such channel (the subdevice has 8)"));
}

TEST_F(BoardCheckTest, AdcRangeOtherThanTheRobotsIsRefused) {
  boards_.board(1).replaceSubdevice(0, COMEDI_SUBD_AI, 16, 0xFFFF, {{-5.0, 5.0}, {-10.0, 10.0}});
  EXPECT_THAT(startError(),
              HasSubstr("/dev/comedi1 subdevice 0 channel 0 (A/D of actuator thumb_j1"));
  EXPECT_THAT(startError(),
              HasSubstr("range 0 is [-5, 5] V, the robot description's adc is [-10, 10] V"));
}

TEST_F(BoardCheckTest, AdcWidthOtherThanTheRobotsIsRefused) {
  boards_.board(1).replaceSubdevice(0, COMEDI_SUBD_AI, 16, 0xFFF, {{-10.0, 10.0}});
  EXPECT_THAT(startError(), HasSubstr("maxdata is 4095, the robot description says adc.bits 16"));
}

TEST_F(BoardCheckTest, MissingRangeIndexIsRefused) {
  config_.adc[3].range = 4;
  EXPECT_THAT(startError(), HasSubstr("/dev/comedi1 subdevice 0 channel 3 (A/D of actuator "
                                      "thumb_j4"));
  EXPECT_THAT(startError(), HasSubstr("no range 4 (the channel has 1)"));
}

TEST_F(BoardCheckTest, CounterWidthOtherThanTheEncodersIsRefused) {
  boards_.board(0).replaceSubdevice(0, COMEDI_SUBD_COUNTER, 16, 0xFFFF'FFFFU);
  EXPECT_THAT(startError(), HasSubstr("the counter's maxdata is 4294967295, the robot description "
                                      "says encoder.counter_bits 16 (maxdata 65535)"));
}

TEST_F(BoardCheckTest, DacNarrowerThanTheOutputRangeIsRefused) {
  boards_.board(2).replaceSubdevice(1, COMEDI_SUBD_AO, 16, 0xFFFF, {{-5.0, 5.0}});
  EXPECT_THAT(startError(), HasSubstr("/dev/comedi2 subdevice 1 channel 0 (D/A of actuator "
                                      "thumb_j1"));
  EXPECT_THAT(startError(), HasSubstr("range 0 is [-5, 5] V, narrower than the robot "
                                      "description's output [-10, 10] V"));
}

TEST_F(BoardCheckTest, MissingSubdeviceIsRefused) {
  config_.watchdog->subdevice = 7;
  EXPECT_THAT(startError(), HasSubstr("/dev/comedi2 subdevice 7 channel 0 (watchdog output"));
  EXPECT_THAT(startError(), HasSubstr("no such subdevice (the board has 3)"));
}

TEST_F(BoardCheckTest, CounterThatRefusesQuadratureIsNamed) {
  boards_.board(0).failConfig(EINVAL);
  EXPECT_THAT(startError(), HasSubstr("/dev/comedi0 subdevice 0 channel 0 (counter of actuator "
                                      "thumb_j1"));
  EXPECT_THAT(startError(), HasSubstr("refused quadrature X4 counting "
                                      "(INSN_CONFIG_SET_COUNTER_MODE): Invalid argument"));
}

TEST_F(BoardCheckTest, BoardThatCannotBeOpenedIsNamedAndTheOthersAreClosed) {
  boards_.board(2).failOpen(true);
  EXPECT_THAT(startError(), HasSubstr("/dev/comedi2: comedi_open failed"));
}

TEST_F(BoardCheckTest, BoardWhoseCycleListFailsDoesNotStart) {
  boards_.board(1).failChannel(0, 9, EIO);
  EXPECT_THAT(startError(), HasSubstr("/dev/comedi1: the cycle's read instruction list failed: "
                                      "Input/output error"));
}

}  // namespace
}  // namespace skillsynth::drivers::daq
