// A run's conditions said in numbers: the held-out suite keeps the training
// suite's names at other magnitudes and directions, so the names alone were
// misread (its kp_plus_20 is Kp x1.12, its balls_shifted_x moves them -2.4 mm).

#include <gtest/gtest.h>

#include <map>
#include <string>

#include "skillsynth/host/physics/swap_suite.hpp"

namespace skillsynth::host::physics {
namespace {

std::map<std::string, std::string> described(int variant) {
  std::map<std::string, std::string> out;
  for (const Perturbation& p : perturbationSuite(14, variant)) {
    out[p.name] = describeConditions(p.conditions);
  }
  return out;
}

TEST(SuiteDescription, SaysTheTrainingAndHeldOutMagnitudesApart) {
  const auto training = described(0);
  const auto held_out = described(1);
  EXPECT_EQ(training.at("kp_plus_20"), "Kp x1.2");
  EXPECT_EQ(held_out.at("kp_plus_20"), "Kp x1.12");
  EXPECT_EQ(held_out.at("kd_plus_20"), "Kd x1.12");
  EXPECT_EQ(training.at("balls_shifted_x"), "balls a +4 mm x, b +4 mm x");
  EXPECT_EQ(held_out.at("balls_shifted_x"), "balls a -2.4 mm x, b -2.4 mm x");
  EXPECT_EQ(held_out.at("balls_staggered_y"), "balls a -3.6 mm y, b +3.6 mm y");
  EXPECT_EQ(held_out.at("ball_mass"), "ball mass x1.6");
  EXPECT_EQ(held_out.at("ball_radius"), "ball radius x0.952");
  EXPECT_EQ(training.at("tilt_minus"), "tilt -3 deg");
  EXPECT_EQ(held_out.at("tilt_plus"), "tilt +1.8 deg");
  EXPECT_EQ(held_out.at("ball_large_metal"), "ball large_metal");
}

TEST(SuiteDescription, NominalAndTheSeedAreNoChange) {
  EXPECT_EQ(describeConditions(nominalSuite().front().conditions), "nominal");
  RunConditions seeded;
  seeded.seed = 7;
  EXPECT_EQ(describeConditions(seeded), "nominal");
}

}  // namespace
}  // namespace skillsynth::host::physics
