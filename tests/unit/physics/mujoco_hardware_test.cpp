// hal/mujoco's backend against the HAL contract (hal/cyclic_io.hpp): raw
// units through the description's encoders and A/D, the DC-motor model's
// saturation and back-EMF, not-started and bad-frame behaviour.

#include "skillsynth/hal/mujoco/mujoco_hardware.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <numbers>
#include <string>

#include "skillsynth/hal/conversions.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/host/kinematics/kinematics_config.hpp"
#include "skillsynth/host/physics/hand_mjcf.hpp"
#include "skillsynth/host/physics/physics_config.hpp"
#include "test_dirs.hpp"

namespace {

namespace hal = skillsynth::hal;
namespace mujoco = skillsynth::hal::mujoco;

const std::string kRobot = std::string(skillsynth::test::sourceDir()) + "/config/gifu_hand.yaml";

class MujocoHardwareTest : public ::testing::Test {
 protected:
  MujocoHardwareTest()
      : config_(hal::loadRobotConfig(kRobot)),
        scene_(mujoco::MujocoScene::fromXml(
            skillsynth::host::physics::generateHandMjcf(
                config_, skillsynth::host::kinematics::loadRobotKinematics(kRobot),
                skillsynth::host::physics::loadPhysicsConfig(kRobot)),
            "gifu")) {
    for (auto& a : config_.actuators) {
      a.plant.adc_noise_a = 0.0;  // exact currents for the checks below
    }
  }
  std::size_t index(const std::string& name) const {
    for (std::size_t i = 0; i < config_.actuators.size(); ++i) {
      if (config_.actuators[i].name == name) {
        return i;
      }
    }
    return 0;
  }
  hal::RobotConfig config_;
  mujoco::MujocoScene scene_;
};

TEST_F(MujocoHardwareTest, NotStartedRefusesCyclicCalls) {
  mujoco::MujocoHardware hw(config_, scene_, mujoco::MujocoOptions{});
  hal::SensorFrame in;
  hal::OutputFrame out;
  out.actuator_count = hw.actuatorCount();
  EXPECT_EQ(hw.readFromRt(in), hal::HalStatus::kNotStarted);
  EXPECT_EQ(hw.writeFromRt(out), hal::HalStatus::kNotStarted);
  hw.start();
  EXPECT_EQ(hw.readFromRt(in), hal::HalStatus::kOk);
  hw.stop();
  EXPECT_EQ(hw.readFromRt(in), hal::HalStatus::kNotStarted);
}

TEST_F(MujocoHardwareTest, EncodersAreTheDescriptionsQuantisedCounts) {
  mujoco::MujocoOptions options;
  const std::size_t prox = index("ring_prox");
  options.initial_position_rad[prox] = 0.4321;
  mujoco::MujocoHardware hw(config_, scene_, options);
  hw.start();
  hal::SensorFrame in;
  ASSERT_EQ(hw.readFromRt(in), hal::HalStatus::kOk);
  ASSERT_EQ(in.actuator_count, 16U);
  EXPECT_EQ(in.encoder_counts[prox],
            hal::countsFromJointRad(config_.actuators[prox].encoder, 0.4321));
  hal::EncoderDecoder decoder(config_.actuators[prox].encoder);
  decoder.reset(in.encoder_counts[prox]);
  // One count is 2 pi / 51200 rad: the decoded angle is within half a count.
  EXPECT_NEAR(decoder.positionRad(), 0.4321, 0.5 * 2.0 * std::numbers::pi / 51200.0 + 1e-12);
  EXPECT_NE(decoder.positionRad(), 0.4321);
}

TEST_F(MujocoHardwareTest, VoltageDrivesTheMotorModelAndSaturates) {
  mujoco::MujocoOptions options;
  const std::size_t j = index("middle_prox");
  options.initial_position_rad[j] = 0.6;
  mujoco::MujocoHardware hw(config_, scene_, options);
  hw.start();
  hal::OutputFrame out;
  out.actuator_count = hw.actuatorCount();
  out.output[j] = 25.0;  // beyond the +-10 V DAC
  ASSERT_EQ(hw.writeFromRt(out), hal::HalStatus::kOk);
  EXPECT_DOUBLE_EQ(hw.appliedOutput(j), 10.0);
  // At standstill i = V / R = 10 V / 20 ohm; after one 2 ms period the joint
  // moves and back-EMF lowers it.
  EXPECT_LT(hw.trueCurrentA(j), 0.5);
  EXPECT_GT(hw.trueCurrentA(j), 0.4);
  for (int i = 0; i < 30; ++i) {
    ASSERT_EQ(hw.writeFromRt(out), hal::HalStatus::kOk);
  }
  EXPECT_GT(hw.truePositionRad(j), 0.6 + 0.05);  // positive volts flex the joint
  hal::SensorFrame in;
  ASSERT_EQ(hw.readFromRt(in), hal::HalStatus::kOk);
  const double measured = hal::currentFromAdcCode(config_.actuators[j].adc, in.adc_codes[j]);
  EXPECT_NEAR(measured, hw.trueCurrentA(j), 1e-4);  // one A/D step is 2 A / 65536
  EXPECT_EQ(hw.simTimeNs(), 31 * 2'000'000);
}

TEST_F(MujocoHardwareTest, BackEmfBoundsTheSpeed) {
  // No-load speed at 10 V: V / (ke N) = 10 / (0.008 x 100) = 12.5 rad/s at the
  // joint; the abduction joint moves freely (no gravity torque about its axis
  // to speak of, no contact), so it must stay below that.
  mujoco::MujocoHardware hw(config_, scene_, mujoco::MujocoOptions{});
  hw.start();
  const std::size_t j = index("index_abd");
  hal::OutputFrame out;
  out.actuator_count = hw.actuatorCount();
  out.output[j] = 10.0;
  double last = hw.truePositionRad(j);
  double fastest = 0.0;
  for (int i = 0; i < 40; ++i) {
    ASSERT_EQ(hw.writeFromRt(out), hal::HalStatus::kOk);
    fastest = std::max(fastest, (hw.truePositionRad(j) - last) / 0.002);
    last = hw.truePositionRad(j);
  }
  EXPECT_GT(fastest, 3.0);
  EXPECT_LT(fastest, 12.5);
}

TEST_F(MujocoHardwareTest, WrongActuatorCountRunsThePeriodAtZero) {
  mujoco::MujocoHardware hw(config_, scene_, mujoco::MujocoOptions{});
  hw.start();
  hal::OutputFrame out;
  out.actuator_count = 3;
  out.output.fill(10.0);
  EXPECT_EQ(hw.writeFromRt(out), hal::HalStatus::kDeviceError);
  EXPECT_DOUBLE_EQ(hw.appliedOutput(0), 0.0);
}

TEST_F(MujocoHardwareTest, PeriodMustBeWholeSteps) {
  config_.period_ns = 2'500'000;  // 2.5 MuJoCo steps of 1 ms
  EXPECT_THROW(mujoco::MujocoHardware(config_, scene_, mujoco::MujocoOptions{}),
               std::invalid_argument);
}

}  // namespace
