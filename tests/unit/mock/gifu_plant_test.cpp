// The mock on the shipped Gifu Hand description: it builds, couples the distal
// joints, and its open-loop figures follow from the YAML's nominal values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "skillsynth/hal/conversions.hpp"
#include "skillsynth/hal/mock/mock_hardware.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"
#include "test_plant.hpp"

namespace skillsynth::hal::mock {
namespace {

using test::runCycles;

RobotConfig loadGifu() {
  const char* source = std::getenv("SKILLSYNTH_SOURCE_DIR");
  const std::filesystem::path root = source != nullptr ? source : ".";
  return loadRobotConfig(root / "config" / "gifu_hand.yaml");
}

std::size_t actuatorIndex(const RobotConfig& config, const std::string& name) {
  for (std::size_t i = 0; i < config.actuators.size(); ++i) {
    if (config.actuators[i].name == name) {
      return i;
    }
  }
  ADD_FAILURE() << "no actuator " << name;
  return 0;
}

TEST(GifuPlant, BuildsSixteenActuatorsAndTwentyCoupledJoints) {
  const RobotConfig config = loadGifu();
  MockHardware mock(config, MockOptions{});
  ASSERT_EQ(mock.actuatorCount(), 16U);
  ASSERT_EQ(mock.kinematicJointCount(), 20U);
  const std::size_t mid = actuatorIndex(config, "index_mid");
  const PlantConfig& p = config.actuators[mid].plant;
  const double n = config.actuators[mid].encoder.gear_ratio;
  // link + N^2 rotor + ratio^2 * distal link
  EXPECT_DOUBLE_EQ(mock.plantParams(mid).inertia_kg_m2,
                   p.link_inertia_kg_m2 + n * n * p.rotor_inertia_kg_m2 + 1.0 * 2.0e-6);
  mock.start();
  (void)runCycles(mock, 2.0, 100);
  for (const char* finger : {"index", "middle", "ring", "little"}) {
    const std::string f = finger;
    EXPECT_DOUBLE_EQ(
        mock.trueKinematicPositionRad(mock.kinematicJointIndex(f + "_dist")),
        mock.trueKinematicPositionRad(mock.kinematicJointIndex(f + "_mid")));  // ratio 1.0
  }
  EXPECT_GT(mock.truePositionRad(mid), 0.1);
}

// The controller commands current: output = units_per_amp * i. The plant is a
// voltage drive, so the two agree at standstill exactly when
// units_per_amp * amplifier_gain = R, as the YAML derives.
TEST(GifuPlant, CommandedCurrentIsTheStallCurrent) {
  const RobotConfig config = loadGifu();
  MockHardware mock(config, MockOptions{});
  mock.start();
  SensorFrame in;
  OutputFrame out;
  out.actuator_count = mock.actuatorCount();
  for (std::size_t i = 0; i < out.actuator_count; ++i) {
    out.output[i] = outputFromCurrent(config.actuators[i].output, 0.3);
  }
  ASSERT_EQ(mock.writeFromRt(out), HalStatus::kOk);
  ASSERT_EQ(mock.readFromRt(in), HalStatus::kOk);
  for (std::size_t i = 0; i < out.actuator_count; ++i) {
    // After one period the back-EMF has taken a little: ke N w / R of it.
    const ActuatorPlantParams& p = mock.plantParams(i);
    const double back_emf_a =
        p.back_emf_v_s_per_rad * p.gear_ratio * mock.trueVelocityRadS(i) / p.winding_resistance_ohm;
    EXPECT_NEAR(mock.trueCurrentA(i) + back_emf_a, 0.3, 1e-12) << config.actuators[i].name;
    // One period is about tau / 8, so the back-EMF has taken under 1 - e^(-1/8) = 12 %.
    EXPECT_GT(back_emf_a, 0.0);
    EXPECT_LT(back_emf_a, 0.12 * 0.3);
  }
}

TEST(GifuPlant, NoLoadSpeedAtFullOutputFollowsTheNominalConstants) {
  RobotConfig config = loadGifu();
  for (auto& a : config.actuators) {  // room to reach steady state
    a.limits.position_min_rad = -1e3;
    a.limits.position_max_rad = 1e3;
  }
  MockHardware mock(config, MockOptions{});
  mock.start();
  (void)runCycles(mock, 10.0, 500);  // 1 s, about 60 mechanical time constants
  for (std::size_t i = 0; i < mock.actuatorCount(); ++i) {
    const ActuatorPlantParams& p = mock.plantParams(i);
    const double n = p.gear_ratio;
    const double r = p.winding_resistance_ohm;
    const double b_total =
        p.viscous_nm_s_per_rad + n * n * p.torque_constant_nm_per_a * p.back_emf_v_s_per_rad / r;
    const double w_ss =
        (n * p.torque_constant_nm_per_a * p.amplifier_gain_v_per_v * 10.0 / r - p.coulomb_nm) /
        b_total;
    if (i == 0) {
      std::printf("gifu: tau = J / b = %.2f ms, no-load speed at 10 V = %.3f rad/s\n",
                  1e3 * p.inertia_kg_m2 / b_total, w_ss);
    }
    EXPECT_NEAR(mock.trueVelocityRadS(i), w_ss, 1e-9 * w_ss) << config.actuators[i].name;
  }
}

TEST(GifuPlant, FullOutputIntoTheStopEndsNearLimitPlusMargin) {
  const RobotConfig config = loadGifu();
  const std::size_t prox = actuatorIndex(config, "index_prox");
  const double stop_rad = config.actuators[prox].limits.position_max_rad + 0.1;
  MockHardware mock(config, MockOptions{});
  mock.start();
  double deepest_rad = 0.0;
  for (int k = 0; k < 500; ++k) {
    (void)runCycles(mock, 10.0, 1);
    deepest_rad = std::max(deepest_rad, mock.truePositionRad(prox) - stop_rad);
  }
  const double final_rad = mock.truePositionRad(prox) - stop_rad;
  std::printf("gifu stop: penetration %.5f rad at rest, %.5f rad deepest\n", final_rad,
              deepest_rad);
  EXPECT_NEAR(final_rad, 1e-3, 0.05e-3);  // stall torque / stiffness, up to f_c / k
  EXPECT_LT(deepest_rad, 0.01);
}

}  // namespace
}  // namespace skillsynth::hal::mock
