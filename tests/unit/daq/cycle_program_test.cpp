// The instruction lists are the layout's: per board, one read list (counter
// then A/D of each actuator) and one write list (D/A of each actuator, then
// the watchdog's INSN_BITS), with the configured subdevices, channels, ranges
// and references; a cycle is one list per board and direction; the counters
// are put in quadrature X4 and armed, the watchdog line made an output.

#include <comedilib.h>
#include <gtest/gtest.h>

#include "daq_test_support.hpp"
#include "skillsynth/drivers/daq/daq_hardware.hpp"

namespace skillsynth::drivers::daq {
namespace {

class OneBoardTest : public ::testing::Test {
 protected:
  hal::RobotConfig robot_ = test::gifuRobot();
  DaqConfig config_ =
      loadDaqConfigFromString(test::oneBoardLayout(robot_, true), "one_board.yaml", robot_);
  fake::FakeBoardSet boards_ = fake::fakeBoardsFor(config_, robot_);
  DaqHardware hw_{robot_, config_, boards_.opener(), DaqHardwareOptions{false}};
};

TEST_F(OneBoardTest, ListsHoldEveryChannelAsConfigured) {
  hw_.start();
  const CycleProgram& p = *hw_.program();
  ASSERT_EQ(p.deviceCount(), 1U);
  const DeviceLists& lists = p.device(0);
  ASSERT_EQ(lists.reads.size(), 32U);
  ASSERT_EQ(lists.writes.size(), 17U);
  ASSERT_EQ(lists.safe.size(), 17U);
  for (unsigned a = 0; a < 16; ++a) {
    const comedi_insn& counter = lists.reads.insn(2 * a);
    EXPECT_EQ(counter.insn, static_cast<unsigned>(INSN_READ));
    EXPECT_EQ(counter.subdev, 0U);
    EXPECT_EQ(counter.chanspec, CR_PACK(a, 0, 0));
    EXPECT_EQ(counter.n, 1U);
    const comedi_insn& adc = lists.reads.insn(2 * a + 1);
    EXPECT_EQ(adc.insn, static_cast<unsigned>(INSN_READ));
    EXPECT_EQ(adc.subdev, 1U);
    EXPECT_EQ(adc.chanspec, CR_PACK(a, 0, AREF_DIFF));
    const comedi_insn& dac = lists.writes.insn(a);
    EXPECT_EQ(dac.insn, static_cast<unsigned>(INSN_WRITE));
    EXPECT_EQ(dac.subdev, 2U);
    EXPECT_EQ(dac.chanspec, CR_PACK(a, 1, AREF_GROUND));
    EXPECT_EQ(lists.safe.insn(a).chanspec, dac.chanspec);
    EXPECT_EQ(lists.safe.word(a), 32768U);  // 0 V on +-10 V, 16 bits
  }
  const comedi_insn& wd = lists.writes.insn(16);
  EXPECT_EQ(wd.insn, static_cast<unsigned>(INSN_BITS));
  EXPECT_EQ(wd.subdev, 3U);
  EXPECT_EQ(wd.n, 2U);
  EXPECT_EQ(lists.writes.word(16, 0), 1U << 5);
  EXPECT_EQ(lists.safe.word(16, 0), 1U << 5);
  EXPECT_EQ(lists.safe.word(16, 1), 0U);
}

TEST_F(OneBoardTest, ACycleIsOneListEachWayAndRunsWhatWasBuilt) {
  hw_.start();
  fake::FakeBoard& board = boards_.board(0);
  const std::size_t before = board.listCalls();
  hal::SensorFrame in;
  hal::OutputFrame out;
  out.actuator_count = 16;
  for (int cycle = 0; cycle < 10; ++cycle) {
    ASSERT_EQ(hw_.readFromRt(in), hal::HalStatus::kOk);
    ASSERT_EQ(board.lastList().size(), 32U);
    EXPECT_EQ(board.lastList()[7].chanspec, CR_PACK(3, 0, AREF_DIFF));
    ASSERT_EQ(hw_.writeFromRt(out), hal::HalStatus::kOk);
    ASSERT_EQ(board.lastList().size(), 17U);
    EXPECT_EQ(board.lastList()[16].insn, static_cast<unsigned>(INSN_BITS));
  }
  EXPECT_EQ(board.listCalls() - before, 20U);
}

TEST_F(OneBoardTest, CountersAreSetToQuadratureX4AndArmedAndTheWatchdogIsAnOutput) {
  hw_.start();
  const auto& configs = boards_.board(0).configs();
  ASSERT_EQ(configs.size(), 33U);
  for (unsigned a = 0; a < 16; ++a) {
    const fake::RecordedInsn& mode = configs[2 * a];
    EXPECT_EQ(mode.subdevice, 0U);
    EXPECT_EQ(mode.chanspec, CR_PACK(a, 0, 0));
    EXPECT_EQ(mode.word0, static_cast<unsigned>(INSN_CONFIG_SET_COUNTER_MODE));
    EXPECT_EQ(mode.word1, static_cast<unsigned>(NI_GPCT_COUNTING_MODE_QUADRATURE_X4_BITS |
                                                NI_GPCT_COUNTING_DIRECTION_HW_UP_DOWN_BITS));
    const fake::RecordedInsn& arm = configs[2 * a + 1];
    EXPECT_EQ(arm.word0, static_cast<unsigned>(INSN_CONFIG_ARM));
    EXPECT_EQ(arm.word1, static_cast<unsigned>(NI_GPCT_ARM_IMMEDIATE));
  }
  EXPECT_EQ(configs[32].word0, static_cast<unsigned>(INSN_CONFIG_DIO_OUTPUT));
  EXPECT_EQ(boards_.board(0).dioOutputs(3), 1U << 5);
}

TEST(GifuLayout, ThreeBoardsMakeTwoReadListsAndOneWriteList) {
  const hal::RobotConfig robot = test::gifuRobot();
  const DaqConfig config = test::gifuDaq(robot);
  fake::FakeBoardSet boards = fake::fakeBoardsFor(config, robot);
  DaqHardware hw(robot, config, boards.opener(), DaqHardwareOptions{false});
  hw.start();
  const CycleProgram& p = *hw.program();
  EXPECT_EQ(p.device(0).reads.size(), 16U);  // counters
  EXPECT_EQ(p.device(0).writes.size(), 0U);
  EXPECT_EQ(p.device(1).reads.size(), 16U);  // A/D
  EXPECT_EQ(p.device(2).reads.size(), 0U);
  EXPECT_EQ(p.device(2).writes.size(), 17U);  // D/A + watchdog
  std::size_t calls[3];
  for (std::size_t d = 0; d < 3; ++d) {
    calls[d] = boards.board(d).listCalls();
  }
  hal::SensorFrame in;
  hal::OutputFrame out;
  out.actuator_count = 16;
  ASSERT_EQ(hw.readFromRt(in), hal::HalStatus::kOk);
  ASSERT_EQ(hw.writeFromRt(out), hal::HalStatus::kOk);
  EXPECT_EQ(boards.board(0).listCalls() - calls[0], 1U);
  EXPECT_EQ(boards.board(1).listCalls() - calls[1], 1U);
  EXPECT_EQ(boards.board(2).listCalls() - calls[2], 1U);
}

}  // namespace
}  // namespace skillsynth::drivers::daq
