// The HardwareInterface side of the mock: start/stop, time, frames, coupling,
// config errors, determinism.
#include "skillsynth/hal/mock/mock_hardware.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "skillsynth/hal/conversions.hpp"
#include "test_plant.hpp"

namespace skillsynth::hal::mock {
namespace {

using test::freeConfig;
using test::runCycles;
using test::testActuator;
using test::testConfig;

TEST(MockHardware, ReadAndWriteBeforeStartAndAfterStopAreRefused) {
  MockHardware mock(testConfig(), MockOptions{});
  SensorFrame in;
  OutputFrame out;
  out.actuator_count = 1;
  EXPECT_EQ(mock.readFromRt(in), HalStatus::kNotStarted);
  EXPECT_EQ(mock.writeFromRt(out), HalStatus::kNotStarted);
  mock.start();
  EXPECT_EQ(mock.readFromRt(in), HalStatus::kOk);
  EXPECT_EQ(mock.writeFromRt(out), HalStatus::kOk);
  mock.stop();
  EXPECT_EQ(mock.readFromRt(in), HalStatus::kNotStarted);
  EXPECT_EQ(mock.writeFromRt(out), HalStatus::kNotStarted);
  EXPECT_EQ(mock.simTimeNs(), 2'000'000);  // only the one accepted write advanced time
}

TEST(MockHardware, EachWriteAdvancesOnePeriodAndStampsCarryTheOffset) {
  MockOptions options;
  options.stamp_offset_ns = 1'000'000'000'000ULL;
  MockHardware mock(testConfig(3), options);
  mock.start();
  EXPECT_EQ(mock.actuatorCount(), 3U);
  const SensorFrame first = runCycles(mock, 0.0, 0);
  EXPECT_EQ(first.stamp_ns, options.stamp_offset_ns);
  EXPECT_EQ(first.actuator_count, 3U);
  const SensorFrame later = runCycles(mock, 0.0, 250);
  EXPECT_EQ(mock.simTimeNs(), 500'000'000);
  EXPECT_EQ(later.stamp_ns, options.stamp_offset_ns + 500'000'000U);
}

TEST(MockHardware, FrameOfTheWrongSizeIsRejectedAndRunsUndriven) {
  MockHardware mock(freeConfig(2), MockOptions{});
  mock.start();
  OutputFrame out;
  out.actuator_count = 1;
  out.output = {5.0, 5.0};
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(mock.writeFromRt(out), HalStatus::kDeviceError);
  }
  EXPECT_EQ(mock.truePositionRad(0), 0.0);
  EXPECT_EQ(mock.truePositionRad(1), 0.0);
  EXPECT_EQ(mock.simTimeNs(), 20'000'000);  // physical time still passed
}

TEST(MockHardware, OutputIsClampedToTheDacRangeAndNanIsZero) {
  const RobotConfig config = freeConfig(3);
  MockHardware mock(config, MockOptions{});
  mock.start();
  OutputFrame out;
  out.actuator_count = 3;
  out.output = {10.0, 1e6, std::nan("")};
  for (int k = 0; k < 50; ++k) {
    ASSERT_EQ(mock.writeFromRt(out), HalStatus::kOk);
  }
  EXPECT_EQ(mock.truePositionRad(1), mock.truePositionRad(0));
  EXPECT_EQ(mock.truePositionRad(2), 0.0);
}

TEST(MockHardware, CoupledDistalJointFollowsAndAddsItsInertia) {
  RobotConfig config = freeConfig(0);
  config.actuators.push_back(testActuator("index_prox"));
  config.actuators.push_back(testActuator("index_mid"));
  config.joints = {"index_prox", "index_mid", "index_dist"};
  CouplingConfig coupling;
  coupling.joint = "index_dist";
  coupling.actuator = "index_mid";
  coupling.ratio = 0.8;
  coupling.link_inertia_kg_m2 = 1e-4;
  config.couplings.push_back(coupling);
  for (auto& a : config.actuators) {
    a.limits.position_min_rad = -1e6;
    a.limits.position_max_rad = 1e6;
  }
  MockHardware mock(config, MockOptions{});
  EXPECT_DOUBLE_EQ(mock.plantParams(0).inertia_kg_m2, 5e-4);
  EXPECT_DOUBLE_EQ(mock.plantParams(1).inertia_kg_m2, 5e-4 + 0.64 * 1e-4);
  ASSERT_EQ(mock.kinematicJointCount(), 3U);
  const std::size_t dist = mock.kinematicJointIndex("index_dist");
  EXPECT_EQ(dist, 2U);
  EXPECT_THROW((void)mock.kinematicJointIndex("thumb"), std::out_of_range);
  mock.start();
  (void)runCycles(mock, 1.0, 50);
  EXPECT_DOUBLE_EQ(mock.trueKinematicPositionRad(dist), 0.8 * mock.truePositionRad(1));
  EXPECT_DOUBLE_EQ(mock.trueKinematicPositionRad(0), mock.truePositionRad(0));
  // Same drive, more inertia: the actuator carrying the coupled link lags.
  EXPECT_LT(mock.truePositionRad(1), mock.truePositionRad(0));
}

TEST(MockHardware, ConfigErrorsNameTheField) {
  RobotConfig config = testConfig(2);
  config.source_file = "config/x.yaml";
  config.actuators[1].plant.winding_resistance_ohm = 0.0;
  try {
    MockHardware mock(config, MockOptions{});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(
        std::string(e.what()).find("config/x.yaml: actuators[1] (a1).plant.winding_resistance_ohm"),
        std::string::npos)
        << e.what();
  }
  RobotConfig bad_coupling = testConfig();
  bad_coupling.couplings.push_back(CouplingConfig{"dist", "nobody", 1.0, 0.0});
  EXPECT_THROW(MockHardware(bad_coupling, MockOptions{}), std::invalid_argument);
  MockOptions zero_substeps;
  zero_substeps.substeps = 0;
  EXPECT_THROW(MockHardware(testConfig(), zero_substeps), std::invalid_argument);
  EXPECT_THROW(MockHardware(RobotConfig{}, MockOptions{}), std::invalid_argument);
}

// Drives a noisy two-actuator plant with a sine and returns a digest of every frame.
std::vector<SensorFrame> noisyRun(std::uint64_t seed) {
  RobotConfig config = freeConfig(2);
  for (auto& a : config.actuators) {
    a.plant.adc_noise_a = 0.005;
  }
  MockOptions options;
  options.seed = seed;
  MockHardware mock(config, options);
  mock.start();
  std::vector<SensorFrame> frames(500);
  OutputFrame out;
  out.actuator_count = 2;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(mock.readFromRt(frames[k]), HalStatus::kOk);
    out.output[0] = 3.0 * std::sin(0.05 * static_cast<double>(k));
    out.output[1] = -out.output[0];
    EXPECT_EQ(mock.writeFromRt(out), HalStatus::kOk);
  }
  return frames;
}

bool sameFrames(const std::vector<SensorFrame>& a, const std::vector<SensorFrame>& b) {
  for (std::size_t k = 0; k < a.size(); ++k) {
    for (std::size_t i = 0; i < 2; ++i) {
      if (a[k].encoder_counts[i] != b[k].encoder_counts[i] ||
          a[k].adc_codes[i] != b[k].adc_codes[i] || a[k].stamp_ns != b[k].stamp_ns) {
        return false;
      }
    }
  }
  return true;
}

TEST(MockHardware, SameSeedGivesIdenticalFramesAndAnotherSeedDoesNot) {
  const auto a = noisyRun(7);
  EXPECT_TRUE(sameFrames(a, noisyRun(7)));
  EXPECT_FALSE(sameFrames(a, noisyRun(8)));
}

}  // namespace
}  // namespace skillsynth::hal::mock
