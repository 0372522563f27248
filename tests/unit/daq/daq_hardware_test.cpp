// The driver's cycle on fake boards: recorded codes in, converted codes out
// (checked against comedilib's comedi_from_phys), the watchdog's toggling,
// the per-actuator faults, and the safe value on every exit path: stop(),
// destruction, a fault, and a process killed by a signal.

#include "skillsynth/drivers/daq/daq_hardware.hpp"

#include <comedilib.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <map>

#include "daq_test_support.hpp"
#include "skillsynth/hal/conversions.hpp"

namespace skillsynth::drivers::daq {
namespace {

constexpr unsigned kCounterSub = 0;  // on /dev/comedi0
constexpr unsigned kAdcSub = 0;      // on /dev/comedi1
constexpr unsigned kDacSub = 1;      // on /dev/comedi2
constexpr unsigned kWatchdogSub = 2;
constexpr std::uint32_t kSafeCode = 32768;  // 0 V on a 16-bit +-10 V D/A

class DaqHardwareTest : public ::testing::Test {
 protected:
  hal::RobotConfig robot_ = test::gifuRobot();
  DaqConfig config_ = test::gifuDaq(robot_);
  fake::FakeBoardSet boards_ = fake::fakeBoardsFor(config_, robot_);
  fake::FakeBoard& counters_ = boards_.board(0);
  fake::FakeBoard& adc_ = boards_.board(1);
  fake::FakeBoard& dac_ = boards_.board(2);
  std::unique_ptr<DaqHardware> hw_ =
      std::make_unique<DaqHardware>(robot_, config_, boards_.opener(), DaqHardwareOptions{false});
  hal::SensorFrame in_{};
  hal::OutputFrame out_{16, {}};

  void cycle(double volts) {
    for (std::size_t a = 0; a < 16; ++a) {
      out_.output[a] = volts;
    }
    (void)hw_->readFromRt(in_);
    (void)hw_->writeFromRt(out_);
  }
  void expectAllSafe() {
    for (unsigned c = 0; c < 16; ++c) {
      EXPECT_EQ(dac_.output(kDacSub, c), kSafeCode) << "channel " << c;
    }
    EXPECT_EQ(dac_.output(kWatchdogSub, 0), 0U);
  }
};

TEST_F(DaqHardwareTest, ReadsPassTheBoardsCodesPerActuator) {
  hw_->start();
  for (unsigned c = 0; c < 16; ++c) {
    counters_.setInput(kCounterSub, c, 1000 + 37 * c);
    adc_.setInput(kAdcSub, c, 30000 + 11 * c);
  }
  ASSERT_EQ(hw_->readFromRt(in_), hal::HalStatus::kOk);
  EXPECT_EQ(in_.actuator_count, 16U);
  EXPECT_GT(in_.stamp_ns, 0U);
  for (unsigned a = 0; a < 16; ++a) {
    EXPECT_EQ(in_.encoder_counts[a], 1000 + 37 * a);
    EXPECT_EQ(in_.adc_codes[a], static_cast<std::int32_t>(30000 + 11 * a));
  }
}

TEST_F(DaqHardwareTest, CounterWrapIsLeftToTheHalsDecoder) {
  hw_->start();
  hal::EncoderDecoder decoder(robot_.actuators[2].encoder);
  counters_.scriptInput(kCounterSub, 2, {65530, 65535, 3, 9});
  ASSERT_EQ(hw_->readFromRt(in_), hal::HalStatus::kOk);
  decoder.reset(in_.encoder_counts[2]);
  const double q0 = decoder.positionRad();
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(hw_->readFromRt(in_), hal::HalStatus::kOk);
    (void)decoder.update(in_.encoder_counts[2]);
  }
  EXPECT_NEAR(decoder.positionRad() - q0, 15 * decoder.radPerCount(), 1e-12);  // 65530 -> 9
}

TEST_F(DaqHardwareTest, WritesAreComedilibsCodesForTheCommandedVolts) {
  hw_->start();
  comedi_range cr{-10.0, 10.0, UNIT_volt};
  for (std::size_t a = 0; a < 16; ++a) {
    out_.output[a] = -9.7 + 1.29 * static_cast<double>(a);
  }
  ASSERT_EQ(hw_->readFromRt(in_), hal::HalStatus::kOk);
  ASSERT_EQ(hw_->writeFromRt(out_), hal::HalStatus::kOk);
  for (unsigned a = 0; a < 16; ++a) {
    EXPECT_EQ(dac_.output(kDacSub, a), comedi_from_phys(out_.output[a], &cr, 0xFFFF)) << a;
  }
}

TEST_F(DaqHardwareTest, WatchdogTogglesEveryCycleAndDropsOnStop) {
  hw_->start();
  for (int i = 0; i < 6; ++i) {
    cycle(1.0);
  }
  hw_->stop();
  const std::vector<std::uint32_t> expected{0, 1, 0, 1, 0, 1, 0, 0};  // start, 6 cycles, stop
  EXPECT_EQ(dac_.history(kWatchdogSub, 0), expected);
  EXPECT_TRUE(hw_->startupWarnings().empty());
}

TEST_F(DaqHardwareTest, WithoutWatchdogStartUpWarnsThatACrashLeavesTheVoltage) {
  config_.watchdog.reset();
  DaqHardware hw(robot_, config_, boards_.opener(), DaqHardwareOptions{false});
  hw.start();
  ASSERT_EQ(hw.startupWarnings().size(), 1U);
  EXPECT_NE(hw.startupWarnings()[0].find("keep their last voltage on the motors"),
            std::string::npos);
}

TEST_F(DaqHardwareTest, StartWritesTheSafeValueFirstAndStopWritesItLastThenCloses) {
  hw_->start();
  EXPECT_EQ(dac_.history(kDacSub, 4).front(), kSafeCode);
  cycle(6.0);
  EXPECT_EQ(dac_.output(kDacSub, 4), fromPhysical(hw_->ranges().dac[4], 6.0));
  hw_->stop();
  expectAllSafe();
  EXPECT_FALSE(dac_.isOpen());
  EXPECT_EQ(hw_->readFromRt(in_), hal::HalStatus::kNotStarted);
  EXPECT_EQ(hw_->writeFromRt(out_), hal::HalStatus::kNotStarted);
}

TEST_F(DaqHardwareTest, DestructionWithoutStopWritesTheSafeValue) {
  hw_->start();
  cycle(-7.0);
  EXPECT_NE(dac_.output(kDacSub, 0), kSafeCode);
  hw_.reset();
  expectAllSafe();
  EXPECT_FALSE(dac_.isOpen());
}

TEST_F(DaqHardwareTest, FailedReadListFaultsTheBoardsActuatorsAndLatchesSafeOutput) {
  hw_->start();
  cycle(6.0);
  adc_.failNextLists(1);
  EXPECT_EQ(hw_->readFromRt(in_), hal::HalStatus::kDeviceError);
  for (std::size_t a = 0; a < 16; ++a) {
    EXPECT_EQ(hw_->actuatorFaults(a), kDaqFaultInstruction) << a;
  }
  // The loop keeps commanding 6 V; the outputs stay safe and the watchdog still.
  for (int i = 0; i < 3; ++i) {
    cycle(6.0);
  }
  expectAllSafe();
  EXPECT_TRUE(hw_->safeOutputLatched());
}

TEST_F(DaqHardwareTest, FailedWriteOnOneChannelStillMakesEveryOtherChannelSafe) {
  hw_->start();
  cycle(6.0);
  dac_.failChannel(kDacSub, 7, EIO);
  ASSERT_EQ(hw_->readFromRt(in_), hal::HalStatus::kOk);
  EXPECT_EQ(hw_->writeFromRt(out_), hal::HalStatus::kDeviceError);
  // The write list stopped at channel 7; the safe list run instruction by
  // instruction reaches the channels after it.
  for (unsigned c = 0; c < 16; ++c) {
    if (c != 7) {
      EXPECT_EQ(dac_.output(kDacSub, c), kSafeCode) << c;
    }
  }
  EXPECT_EQ(hw_->actuatorFaults(3), kDaqFaultInstruction);
}

TEST_F(DaqHardwareTest, SaturatedAdcFaultsOnlyItsActuator) {
  hw_->start();
  cycle(1.0);
  adc_.setInput(kAdcSub, 9, 0xFFFF);
  // The read itself worked: the saturation is actuator 9's status alone.
  EXPECT_EQ(hw_->readFromRt(in_), hal::HalStatus::kOk);
  for (std::size_t a = 0; a < 16; ++a) {
    EXPECT_EQ(hw_->actuatorFaults(a), a == 9 ? kDaqFaultAdcSaturated : kDaqFaultNone) << a;
    EXPECT_EQ(in_.status[a], a == 9 ? hal::ActuatorStatus::kSaturated : hal::ActuatorStatus::kOk)
        << a;
  }
  (void)hw_->writeFromRt(out_);
  expectAllSafe();
}

TEST_F(DaqHardwareTest, CounterStuckWhileDrivenFaultsAfterTheStuckTime) {
  hw_->start();
  // ceil(stuck_encoder_time_s / period) = 0.2 s / 2 ms cycles of no change
  // while the D/A drives more than stuck_encoder_current_a * units_per_amp
  // (0.25 A * 20 V/A = 5 V). Actuator 2 is driven at 8 V and stuck; 3 is
  // driven and moving; the others are still but idle (0 V).
  const int limit = 100;
  for (int i = 0; i < limit + 1; ++i) {
    counters_.setInput(kCounterSub, 3, static_cast<std::uint32_t>(i));
    for (std::size_t a = 0; a < 16; ++a) {
      out_.output[a] = (a == 2 || a == 3) ? 8.0 : 0.0;
    }
    ASSERT_EQ(hw_->readFromRt(in_), hal::HalStatus::kOk) << "cycle " << i;
    // Stuck is actuator 2's device error, from the stuck time on.
    ASSERT_EQ(in_.status[2],
              i < limit ? hal::ActuatorStatus::kOk : hal::ActuatorStatus::kDeviceError)
        << "cycle " << i;
    ASSERT_EQ(in_.status[3], hal::ActuatorStatus::kOk) << "cycle " << i;
    (void)hw_->writeFromRt(out_);
  }
  for (std::size_t a = 0; a < 16; ++a) {
    EXPECT_EQ(hw_->actuatorFaults(a), a == 2 ? kDaqFaultCounterStuck : kDaqFaultNone) << a;
  }
  expectAllSafe();
}

TEST_F(DaqHardwareTest, WrongActuatorCountWritesTheSafeValue) {
  hw_->start();
  cycle(6.0);
  out_.actuator_count = 15;
  ASSERT_EQ(hw_->readFromRt(in_), hal::HalStatus::kOk);
  EXPECT_EQ(hw_->writeFromRt(out_), hal::HalStatus::kDeviceError);
  expectAllSafe();
}

// ---- a process that dies: the fatal-signal guard runs the safe lists.

// Runs the driver in a child that commands 7 V, then `die()`s; returns the
// last code the child wrote to each D/A channel and the signal it died of.
std::pair<std::map<unsigned, std::uint32_t>, int> lastCodesOfChild(void (*die)()) {
  int fds[2];
  if (::pipe(fds) != 0) {
    ADD_FAILURE() << "pipe";
    return {};
  }
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    const hal::RobotConfig robot = test::gifuRobot();
    const DaqConfig config = test::gifuDaq(robot);
    fake::FakeBoardSet boards = fake::fakeBoardsFor(config, robot);
    boards.board(2).keepHistory(false);
    boards.board(2).setWriteMirror(fds[1]);
    DaqHardware hw(robot, config, boards.opener());  // guard on: the default
    hw.start();
    hal::SensorFrame in{};
    hal::OutputFrame out{16, {}};
    out.output.fill(7.0);
    for (int i = 0; i < 5; ++i) {
      (void)hw.readFromRt(in);
      (void)hw.writeFromRt(out);
    }
    die();
    ::_exit(3);  // not reached
  }
  ::close(fds[1]);
  std::map<unsigned, std::uint32_t> last;
  fake::MirrorRecord r{};
  std::size_t seven_volt_writes = 0;
  while (::read(fds[0], &r, sizeof r) == static_cast<ssize_t>(sizeof r)) {
    if (r.subdevice == kDacSub) {
      last[r.channel] = r.code;
      seven_volt_writes += r.code == fromPhysical({-10.0, 10.0, RangeUnit::kVolt, 0xFFFF}, 7.0);
    }
  }
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_EQ(seven_volt_writes, 5U * 16U);
  return {last, WIFSIGNALED(status) ? WTERMSIG(status) : -1};
}

void expectChildLeftSafe(void (*die)(), int signal) {
  const auto [last, died_of] = lastCodesOfChild(die);
  EXPECT_EQ(died_of, signal);
  ASSERT_EQ(last.size(), 16U);
  for (const auto& [channel, code] : last) {
    EXPECT_EQ(code, kSafeCode) << "channel " << channel;
  }
}

TEST(DaqExitPaths, SigtermLeavesEveryOutputSafe) {
  expectChildLeftSafe([] { (void)::kill(::getpid(), SIGTERM); }, SIGTERM);
}

TEST(DaqExitPaths, AbortLeavesEveryOutputSafe) {
  expectChildLeftSafe([] { std::abort(); }, SIGABRT);
}

TEST(DaqExitPaths, SegmentationFaultLeavesEveryOutputSafe) {
  expectChildLeftSafe([] { (void)std::raise(SIGSEGV); }, SIGSEGV);
}

}  // namespace
}  // namespace skillsynth::drivers::daq
