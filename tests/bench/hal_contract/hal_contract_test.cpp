// One contract, every backend: what hal/cyclic_io.hpp and hal/device_control.hpp
// promise, checked on the bench mock, the CiA 402 drives and the packed-frame
// hand over the virtual CAN bus, and the Gifu Hand's Comedi boards (fakes
// in front of the bench plant). A backend that passes here can be put under
// the controller; what is particular to one backend stays in its own tests.

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "../../support/daq_plant_boards.hpp"
#include "skillsynth/can/can_config_loader.hpp"
#include "skillsynth/can/sim/virtual_can_rig.hpp"
#include "skillsynth/hal/conversions.hpp"
#include "skillsynth/hal/hardware_interface.hpp"
#include "skillsynth/hal/mock/mock_hardware.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"

namespace skillsynth::hal {
namespace {

std::filesystem::path configPath(const std::string& name) {
  const char* src = std::getenv("SKILLSYNTH_SOURCE_DIR");
  return std::filesystem::path(src != nullptr ? src : ".") / "config" / name;
}

// --- the backends, each behind the same small face -------------------------

class MockBackend {
 public:
  static constexpr const char* kName = "mock";
  MockBackend()
      : robot_(loadRobotConfig(configPath("gifu_hand.yaml"))), hw_(robot_, mock::MockOptions{}) {}
  HardwareInterface& hw() { return hw_; }
  const RobotConfig& robot() const { return robot_; }
  double truePositionRad(std::size_t i) const { return hw_.truePositionRad(i); }

 private:
  RobotConfig robot_;
  mock::MockHardware hw_;
};

class CanBackend {
 public:
  explicit CanBackend(const char* file)
      : robot_(loadRobotConfig(configPath(file))),
        config_(can::loadCanConfig(configPath(file), robot_)),
        rig_(std::make_unique<can::sim::VirtualCanRig>(robot_, config_)) {}
  HardwareInterface& hw() { return rig_->hardware(); }
  const RobotConfig& robot() const { return robot_; }
  double truePositionRad(std::size_t i) const { return rig_->plant().truePositionRad(i); }

 private:
  RobotConfig robot_;
  can::CanConfig config_;
  std::unique_ptr<can::sim::VirtualCanRig> rig_;
};

struct Cia402Backend : CanBackend {
  static constexpr const char* kName = "cia402 (ur5, virtual bus)";
  Cia402Backend() : CanBackend("ur5.yaml") {}
};

struct PackedHandBackend : CanBackend {
  static constexpr const char* kName = "packed hand (gifu_hand, virtual bus)";
  PackedHandBackend() : CanBackend("gifu_hand.yaml") {}
};

// The DAQ driver on the fake boards in front of the bench plant.
class DaqBackend {
 public:
  static constexpr const char* kName = "daq (gifu_hand, fake comedi boards)";
  DaqBackend() : rig_(loadRobotConfig(configPath("gifu_hand.yaml"))) {}
  HardwareInterface& hw() { return rig_.hw(); }
  const RobotConfig& robot() const { return rig_.robot(); }
  double truePositionRad(std::size_t i) const { return rig_.plant().truePositionRad(i); }

 private:
  test::DaqPlantBoards rig_;
};

// --- the contract ----------------------------------------------------------

template <typename Backend>
class HalContract : public ::testing::Test {
 protected:
  Backend b;
  SensorFrame in;
  OutputFrame out;

  std::size_t n() const { return b.robot().actuators.size(); }
  void safeOutputs() {
    out.actuator_count = n();
    for (std::size_t i = 0; i < n(); ++i) {
      out.output[i] = b.hw().safeOutput(i);
    }
  }
  /// One cycle as the executive runs it: read, then write.
  HalStatus cycle() {
    const HalStatus r = b.hw().readFromRt(in);
    const HalStatus w = b.hw().writeFromRt(out);
    return r != HalStatus::kOk ? r : w;
  }
};

using Backends = ::testing::Types<MockBackend, Cia402Backend, PackedHandBackend, DaqBackend>;
class BackendNames {
 public:
  template <typename T>
  static std::string GetName(int /*unused*/) {
    std::string s = T::kName;
    for (char& c : s) {
      if (std::isalnum(static_cast<unsigned char>(c)) == 0) {
        c = '_';
      }
    }
    return s;
  }
};
TYPED_TEST_SUITE(HalContract, Backends, BackendNames);

TYPED_TEST(HalContract, ActuatorCountIsTheDescriptions) {
  EXPECT_EQ(this->b.hw().actuatorCount(), this->n());
}

TYPED_TEST(HalContract, CyclicCallsBeforeStartAndAfterStopAreNotStarted) {
  this->safeOutputs();
  EXPECT_EQ(this->b.hw().readFromRt(this->in), HalStatus::kNotStarted);
  EXPECT_EQ(this->b.hw().writeFromRt(this->out), HalStatus::kNotStarted);
  this->b.hw().start();
  EXPECT_EQ(this->cycle(), HalStatus::kOk);
  this->b.hw().stop();
  EXPECT_EQ(this->b.hw().readFromRt(this->in), HalStatus::kNotStarted);
  EXPECT_EQ(this->b.hw().writeFromRt(this->out), HalStatus::kNotStarted);
  this->b.hw().stop();  // idempotent
  EXPECT_EQ(this->b.hw().readFromRt(this->in), HalStatus::kNotStarted);
}

TYPED_TEST(HalContract, EveryReadFillsEveryActuatorWithAStatusAndAStampThatAdvances) {
  this->b.hw().start();
  this->safeOutputs();
  std::uint64_t last_stamp = 0;
  for (int k = 0; k < 50; ++k) {
    // A poisoned frame: whatever the backend does not fill shows.
    this->in.actuator_count = 0;
    for (std::size_t i = 0; i < this->n(); ++i) {
      this->in.status[i] = static_cast<ActuatorStatus>(0xEE);
    }
    ASSERT_EQ(this->cycle(), HalStatus::kOk) << "cycle " << k;
    ASSERT_EQ(this->in.actuator_count, this->n());
    for (std::size_t i = 0; i < this->n(); ++i) {
      ASSERT_EQ(this->in.status[i], ActuatorStatus::kOk) << "cycle " << k << " actuator " << i;
    }
    // 0 means "no stamp" (cyclic_io.hpp); the mock's simulated clock reads 0
    // at its first sample, every backend's stamps increase from then on.
    if (k > 0) {
      ASSERT_GT(this->in.stamp_ns, last_stamp) << "cycle " << k << ": stamps must increase";
    }
    last_stamp = this->in.stamp_ns;
  }
  this->b.hw().stop();
}

TYPED_TEST(HalContract, SafeOutputsAreFiniteAndHoldThePlantStill) {
  this->b.hw().start();
  this->safeOutputs();
  for (std::size_t i = 0; i < this->n(); ++i) {
    ASSERT_TRUE(std::isfinite(this->b.hw().safeOutput(i))) << i;
  }
  ASSERT_EQ(this->cycle(), HalStatus::kOk);
  std::vector<double> q0(this->n());
  for (std::size_t i = 0; i < this->n(); ++i) {
    q0[i] = this->b.truePositionRad(i);
  }
  for (int k = 0; k < 250; ++k) {  // 0.5 s at 500 Hz
    ASSERT_EQ(this->cycle(), HalStatus::kOk);
  }
  for (std::size_t i = 0; i < this->n(); ++i) {
    // Gravity-free bench plant at rest: safe outputs leave it where it was.
    EXPECT_NEAR(this->b.truePositionRad(i), q0[i], 1e-3) << this->b.robot().actuators[i].name;
  }
  this->b.hw().stop();
}

TYPED_TEST(HalContract, AnOutputMovesItsOwnJointOnlyAndTheEncoderSeesIt) {
  this->b.hw().start();
  this->safeOutputs();
  ASSERT_EQ(this->cycle(), HalStatus::kOk);
  const std::size_t j = this->n() / 2;
  const EncoderConfig& enc = this->b.robot().actuators[j].encoder;
  const std::uint32_t counts0 = this->in.encoder_counts[j];
  std::vector<double> q0(this->n());
  for (std::size_t i = 0; i < this->n(); ++i) {
    q0[i] = this->b.truePositionRad(i);
  }
  // A small positive current's worth of output on joint j for 0.1 s.
  const double units =
      this->b.hw().safeOutput(j) + 0.05 * this->b.robot().actuators[j].output.units_per_amp;
  this->out.output[j] = units;
  for (int k = 0; k < 50; ++k) {
    ASSERT_EQ(this->cycle(), HalStatus::kOk);
  }
  // The read reports the plant as the last write left it.
  const double moved = this->b.truePositionRad(j) - q0[j];
  ASSERT_EQ(this->b.hw().readFromRt(this->in), HalStatus::kOk);
  EXPECT_GT(moved, 1e-3) << "joint " << j << " did not move under a positive output";
  // What the encoder reports is the plant's motion, to one count.
  EncoderDecoder decoder(enc);
  decoder.reset(counts0);
  const double start_rad = decoder.positionRad();
  const double seen = decoder.update(this->in.encoder_counts[j]) - start_rad;
  EXPECT_NEAR(seen, moved, 2.0 * decoder.radPerCount() + 1e-4);
  for (std::size_t i = 0; i < this->n(); ++i) {
    if (i != j) {
      EXPECT_NEAR(this->b.truePositionRad(i), q0[i], 1e-3) << "joint " << i << " moved too";
    }
  }
  this->b.hw().stop();
}

}  // namespace
}  // namespace skillsynth::hal
