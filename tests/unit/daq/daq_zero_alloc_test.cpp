// The DAQ driver's cycle allocates nothing: 100 000 read+write cycles of the
// Gifu layout on fake boards (histories off, as a board keeps none), with
// changing commands and inputs, and the calling thread's heap allocation and
// free counts (interposed allocator, tests/support/alloc_counter.cpp) do not
// move. The fake's own interpretation is inside the count too, so a driver
// change that allocates per cycle cannot hide behind it.

#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "daq_test_support.hpp"
#include "skillsynth/drivers/daq/daq_hardware.hpp"

namespace skillsynth::drivers::daq {
namespace {

TEST(DaqZeroAlloc, HundredThousandCyclesAllocateNothing) {
  const hal::RobotConfig robot = test::gifuRobot();
  const DaqConfig config = test::gifuDaq(robot);
  fake::FakeBoardSet boards = fake::fakeBoardsFor(config, robot);
  for (auto& b : boards.boards) {
    b->keepHistory(false);
  }
  DaqHardware hw(robot, config, boards.opener(), DaqHardwareOptions{false});
  hw.start();
  hal::SensorFrame in{};
  hal::OutputFrame out{robot.actuators.size(), {}};
  // Counter inputs are set outside the counted window only once; they change
  // through the script (a script is read without allocating).
  std::vector<std::uint32_t> ramp(1000);
  for (std::size_t i = 0; i < ramp.size(); ++i) {
    ramp[i] = static_cast<std::uint32_t>(i * 7);
  }
  for (unsigned c = 0; c < 16; ++c) {
    boards.board(0).scriptInput(0, c, ramp);
  }
  const std::uint64_t allocs = skillsynth::test::threadAllocations();
  const std::uint64_t frees = skillsynth::test::threadFrees();
  for (int k = 0; k < 100'000; ++k) {
    for (std::size_t a = 0; a < out.actuator_count; ++a) {
      out.output[a] = 0.0001 * static_cast<double>(k % 20'000) - 1.0;
    }
    if (hw.readFromRt(in) != hal::HalStatus::kOk || hw.writeFromRt(out) != hal::HalStatus::kOk) {
      FAIL() << "cycle " << k << " failed";
    }
  }
  EXPECT_EQ(skillsynth::test::threadAllocations() - allocs, 0U);
  EXPECT_EQ(skillsynth::test::threadFrees() - frees, 0U);
  EXPECT_FALSE(hw.safeOutputLatched());
  // The counter did what was scripted: the last read is the script's end.
  EXPECT_EQ(in.encoder_counts[0], 999U * 7U);
}

TEST(DaqZeroAlloc, TheCounterSeesAnAllocation) {
  const std::uint64_t before = skillsynth::test::threadAllocations();
  int* volatile p = new int(3);  // volatile: the allocation cannot be elided
  EXPECT_EQ(skillsynth::test::threadAllocations() - before, 1U);
  delete p;
}

}  // namespace
}  // namespace skillsynth::drivers::daq
