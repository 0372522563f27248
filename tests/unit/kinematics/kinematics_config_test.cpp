// The kinematics: section loader: every shipped description loads, bad input
// is named by file and line.
#include "skillsynth/host/kinematics/kinematics_config.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "skillsynth/host/input_error.hpp"

namespace skillsynth::host::kinematics {
namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string loadError(const std::string& path) {
  try {
    (void)loadRobotKinematics(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(KinematicsConfig, ShippedDescriptionsLoad) {
  for (const char* name : {"ur3", "ur5", "ur10", "ur5e", "ur10e"}) {
    const RobotKinematics r = loadRobotKinematics(std::string("config/") + name + ".yaml");
    EXPECT_EQ(r.model, KinematicsModel::kUr) << name;
    EXPECT_EQ(r.chain.dof(), 6) << name;
    EXPECT_NE(r.source.find("Universal Robots"), std::string::npos) << name;
  }
  for (const char* name : {"iiwa7", "iiwa14"}) {
    const RobotKinematics r = loadRobotKinematics(std::string("config/") + name + ".yaml");
    EXPECT_EQ(r.model, KinematicsModel::kChain) << name;
    EXPECT_EQ(r.chain.dof(), 7) << name;
    EXPECT_NE(r.source.find("KUKA"), std::string::npos) << name;
  }
  const RobotKinematics hand = loadRobotKinematics("config/gifu_hand.yaml");
  EXPECT_EQ(hand.model, KinematicsModel::kGifuHand);
  EXPECT_EQ(hand.hand.fingers.size(), 4U);
  EXPECT_EQ(hand.hand.thumb.dof(), 4);
  EXPECT_EQ(hand.hand.thumb.joints()[0].name, "thumb_j1");
  EXPECT_EQ(hand.hand.table.abduction_bins, 70);
  EXPECT_EQ(hand.hand.table.flexion_bins, 90);
}

TEST(KinematicsConfig, ErrorsNameFileAndLine) {
  const std::string bad_number = writeTemp("kin_bad_number.yaml",
                                           "name: x\n"
                                           "kinematics:\n"
                                           "  model: chain\n"
                                           "  joints:\n"
                                           "    - {name: j1, d_m: abc, range_rad: [-1, 1]}\n");
  EXPECT_NE(loadError(bad_number).find("kin_bad_number.yaml:5: d_m: expected a number"),
            std::string::npos)
      << loadError(bad_number);

  const std::string bad_range = writeTemp("kin_bad_range.yaml",
                                          "kinematics:\n"
                                          "  model: chain\n"
                                          "  joints:\n"
                                          "    - {name: j1, range_rad: [1, -1]}\n");
  EXPECT_NE(loadError(bad_range).find(":4: range_rad: min must be below max"), std::string::npos)
      << loadError(bad_range);

  const std::string bad_model = writeTemp("kin_bad_model.yaml", "kinematics:\n  model: delta\n");
  EXPECT_NE(loadError(bad_model).find("model: expected ur, chain or gifu_hand"), std::string::npos);

  const std::string none = writeTemp("kin_none.yaml", "name: x\n");
  EXPECT_NE(loadError(none).find("no 'kinematics:' section"), std::string::npos);
  EXPECT_NE(loadError("config/does_not_exist.yaml").find("cannot read"), std::string::npos);
}

}  // namespace
}  // namespace skillsynth::host::kinematics
