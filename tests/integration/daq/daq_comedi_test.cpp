// The DAQ driver's real comedilib path against the kernel's comedi_test
// driver, inside the RT virtual machine (registered with the rtvm hook:
// /dev/comedi0 is attached to comedi_test there: 8 A/D and 8 D/A channels,
// 16 bits, +-10 V and +-5 V, every D/A code read back on the A/D channel of
// the same number). On a machine without /dev/comedi0 every test skips.
//
// comedi_test has no counters, so the layout's encoders sit on a fake board
// (the DeviceOpener picks the backend per board) while the A/D and D/A go
// through comedilib to the kernel: start-up checks against the ranges the
// kernel reports, the safe value at start and on stop, D/A writes read back
// through the A/D read list, a saturated reading faulting its actuator, and
// the time of one read+write cycle through the two ioctls.

#include <comedilib.h>
#include <gtest/gtest.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "skillsynth/drivers/daq/comedi/comedi_device.hpp"
#include "skillsynth/drivers/daq/daq_config_loader.hpp"
#include "skillsynth/drivers/daq/daq_hardware.hpp"
#include "skillsynth/drivers/daq/fake/fake_layout.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"

namespace skillsynth::drivers::daq {
namespace {

constexpr const char* kDevice = "/dev/comedi0";
constexpr std::size_t kChannels = 8;  // comedi_test's N_CHANS
constexpr unsigned kAiSub = 0;
constexpr unsigned kAoSub = 1;
constexpr std::uint32_t kSafeCode = 32768;  // 0 V, 16 bits, +-10 V

// The first 8 Gifu actuators (thumb and index, middle_abd): as many as
// comedi_test has channels.
hal::RobotConfig eightActuators() {
  const char* src = std::getenv("SKILLSYNTH_SOURCE_DIR");
  hal::RobotConfig robot = hal::loadRobotConfig(std::filesystem::path(src != nullptr ? src : ".") /
                                                "config" / "gifu_hand.yaml");
  robot.actuators.resize(kChannels);
  robot.couplings.clear();
  robot.joints.clear();
  for (const auto& a : robot.actuators) {
    robot.joints.push_back(a.name);
  }
  return robot;
}

std::string layout(const hal::RobotConfig& robot, unsigned adc_range) {
  std::string list;
  for (std::size_t a = 0; a < robot.actuators.size(); ++a) {
    list += "    - {joint: " + robot.actuators[a].name + ", channel: " + std::to_string(a) + "}\n";
  }
  return "devices:\n  - {name: encoders, path: fake-counters}\n"
         "  - {name: test, path: " +
         std::string(kDevice) +
         "}\n"
         "counters:\n  device: encoders\n  subdevice: 0\n  mode: quadrature_x4\n  channels:\n" +
         list + "adc:\n  device: test\n  subdevice: 0\n  range: " + std::to_string(adc_range) +
         "\n  aref: ground\n  channels:\n" + list +
         "dac:\n  device: test\n  subdevice: 1\n  range: 0\n  aref: ground\n  safe_v: 0.0\n"
         "  channels:\n" +
         list;
}

class ComediTestDriver : public ::testing::Test {
 protected:
  void SetUp() override {
    if (::access(kDevice, R_OK | W_OK) != 0) {
      GTEST_SKIP() << kDevice << " not present: runs inside the RT VM (ctest -L rtvm)";
    }
    config_ = loadDaqConfigFromString(layout(robot_, 0), "comedi_test_layout", robot_);
    boards_ = fake::fakeBoardsFor(config_, robot_);
    boards_.boards.resize(1);  // only the counters are fake
  }

  DeviceOpener opener() {
    return [this](const DaqDeviceConfig& d) -> std::unique_ptr<DaqDevice> {
      return d.path == kDevice ? openComediDevice(d.path) : boards_.board(0).open();
    };
  }

  // The D/A channel's code as the kernel holds it (comedi_test's AO read-back),
  // through comedilib on a handle of its own.
  static std::uint32_t aoReadback(unsigned channel) {
    comedi_t* dev = comedi_open(kDevice);
    lsampl_t code = 0;
    EXPECT_EQ(comedi_data_read(dev, kAoSub, channel, 0, AREF_GROUND, &code), 1);
    comedi_close(dev);
    return code;
  }

  hal::RobotConfig robot_ = eightActuators();
  DaqConfig config_;
  fake::FakeBoardSet boards_;
};

TEST_F(ComediTestDriver, RangesAreThoseComedilibReports) {
  DaqHardware hw(robot_, config_, opener(), DaqHardwareOptions{false});
  hw.start();
  comedi_t* dev = comedi_open(kDevice);
  ASSERT_NE(dev, nullptr);
  for (unsigned c = 0; c < kChannels; ++c) {
    const comedi_range* ai = comedi_get_range(dev, kAiSub, c, 0);
    const comedi_range* ao = comedi_get_range(dev, kAoSub, c, 0);
    ASSERT_NE(ai, nullptr);
    ASSERT_NE(ao, nullptr);
    EXPECT_EQ(hw.ranges().adc[c].min, ai->min);
    EXPECT_EQ(hw.ranges().adc[c].max, ai->max);
    EXPECT_EQ(hw.ranges().adc[c].maxdata, comedi_get_maxdata(dev, kAiSub, c));
    EXPECT_EQ(hw.ranges().dac[c].min, ao->min);
    EXPECT_EQ(hw.ranges().dac[c].max, ao->max);
    EXPECT_EQ(hw.ranges().dac[c].maxdata, comedi_get_maxdata(dev, kAoSub, c));
  }
  std::printf("comedi_test range 0: [%.9g, %.9g] V, maxdata %u\n", hw.ranges().adc[0].min,
              hw.ranges().adc[0].max, hw.ranges().adc[0].maxdata);
  comedi_close(dev);
}

TEST_F(ComediTestDriver, DacWritesReadBackThroughTheAdcListAndStopLeavesTheSafeValue) {
  DaqHardware hw(robot_, config_, opener(), DaqHardwareOptions{false});
  hw.start();
  for (unsigned c = 0; c < kChannels; ++c) {
    EXPECT_EQ(aoReadback(c), kSafeCode) << "start writes the safe value, channel " << c;
  }
  hal::SensorFrame in{};
  hal::OutputFrame out{kChannels, {}};
  comedi_range cr{-10.0, 10.0, UNIT_volt};
  for (int cycle = 0; cycle < 3; ++cycle) {
    for (std::size_t a = 0; a < kChannels; ++a) {
      out.output[a] = -8.5 + 2.1 * static_cast<double>(a) + 0.3 * cycle;
    }
    ASSERT_EQ(hw.writeFromRt(out), hal::HalStatus::kOk);
    ASSERT_EQ(hw.readFromRt(in), hal::HalStatus::kOk);
    for (std::size_t a = 0; a < kChannels; ++a) {
      EXPECT_EQ(static_cast<std::uint32_t>(in.adc_codes[a]),
                comedi_from_phys(out.output[a], &cr, 0xFFFF))
          << "channel " << a << " cycle " << cycle;
    }
  }
  hw.stop();
  for (unsigned c = 0; c < kChannels; ++c) {
    EXPECT_EQ(aoReadback(c), kSafeCode) << "stop writes the safe value, channel " << c;
  }
}

TEST_F(ComediTestDriver, SaturatedReadingFaultsItsActuatorAndTheNextWriteIsSafe) {
  DaqHardware hw(robot_, config_, opener(), DaqHardwareOptions{false});
  hw.start();
  hal::SensorFrame in{};
  hal::OutputFrame out{kChannels, {}};
  out.output[3] = -10.0;  // code 0 on the D/A, read back as code 0: the A/D's rail
  ASSERT_EQ(hw.writeFromRt(out), hal::HalStatus::kOk);
  // The read worked; the saturation is actuator 3's own status.
  EXPECT_EQ(hw.readFromRt(in), hal::HalStatus::kOk);
  EXPECT_EQ(in.status[3], hal::ActuatorStatus::kSaturated);
  EXPECT_EQ(in.status[2], hal::ActuatorStatus::kOk);
  EXPECT_EQ(hw.actuatorFaults(3), kDaqFaultAdcSaturated);
  EXPECT_EQ(hw.actuatorFaults(2), kDaqFaultNone);
  out.output.fill(4.0);
  (void)hw.writeFromRt(out);
  for (unsigned c = 0; c < kChannels; ++c) {
    EXPECT_EQ(aoReadback(c), kSafeCode) << c;
  }
}

TEST_F(ComediTestDriver, RangeOtherThanTheRobotsIsRefusedNamingTheChannel) {
  config_ = loadDaqConfigFromString(layout(robot_, 1), "comedi_test_layout", robot_);
  DaqHardware hw(robot_, config_, opener(), DaqHardwareOptions{false});
  try {
    hw.start();
    ADD_FAILURE() << "started with the +-5 V range";
  } catch (const DaqStartupError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/comedi0 subdevice 0 channel 0 (A/D of actuator "
                                         "thumb_j1"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("range 1 is [-5, 5] V"), std::string::npos) << e.what();
  }
}

TEST_F(ComediTestDriver, CycleTimeThroughTheKernel) {
  DaqHardware hw(robot_, config_, opener(), DaqHardwareOptions{false});
  hw.start();
  hal::SensorFrame in{};
  hal::OutputFrame out{kChannels, {}};
  constexpr int kCycles = 2000;
  std::vector<std::int64_t> ns;
  ns.reserve(kCycles);
  for (int i = 0; i < kCycles; ++i) {
    out.output.fill(0.001 * (i % 1000));
    timespec t0{};
    timespec t1{};
    clock_gettime(CLOCK_MONOTONIC, &t0);
    const hal::HalStatus r = hw.readFromRt(in);
    const hal::HalStatus w = hw.writeFromRt(out);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    ASSERT_EQ(r, hal::HalStatus::kOk);
    ASSERT_EQ(w, hal::HalStatus::kOk);
    ns.push_back((t1.tv_sec - t0.tv_sec) * 1'000'000'000LL + (t1.tv_nsec - t0.tv_nsec));
  }
  std::sort(ns.begin(), ns.end());
  // A figure for the report, not an assertion (timings under emulation vary).
  std::printf(
      "daq cycle on comedi_test (8 A/D + 8 D/A via comedilib, 8 fake counters): "
      "median %lld ns, p99 %lld ns, max %lld ns over %d cycles\n",
      static_cast<long long>(ns[ns.size() / 2]), static_cast<long long>(ns[ns.size() * 99 / 100]),
      static_cast<long long>(ns.back()), kCycles);
}

}  // namespace
}  // namespace skillsynth::drivers::daq
