// The stored reference offsets (skillsynth home --save -> skillsynth-rt
// --offsets): what the writer formats the reader takes back exactly, and a
// file that is not this robot's, names a joint it lacks, or holds a
// non-number is refused with file:line: field.
#include "skillsynth/hal/stored_offsets.hpp"

#include <gtest/gtest.h>

#include <string>

#include "skillsynth/hal/config_error.hpp"

namespace skillsynth::hal {
namespace {

RobotConfig twoJoints() {
  RobotConfig c;
  c.name = "arm";
  c.actuators.resize(2);
  c.actuators[0].name = "base";
  c.actuators[1].name = "tip";
  return c;
}

std::string errorOf(const std::string& text) {
  try {
    (void)loadStoredOffsetsFromString(text, "offsets.yaml", twoJoints());
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(StoredOffsets, WhatIsWrittenIsReadBackExactly) {
  const StoredOffsets written{0.1234567890123456789, std::nullopt};
  const std::string text = formatStoredOffsets("arm", {"base", "tip"}, written);
  const StoredOffsets read = loadStoredOffsetsFromString(text, "offsets.yaml", twoJoints());
  ASSERT_EQ(read.size(), 2U);
  ASSERT_TRUE(read[0].has_value());
  EXPECT_EQ(*read[0], *written[0]);  // %.17g: the same double
  EXPECT_FALSE(read[1].has_value());
}

TEST(StoredOffsets, NoOffsetAtAllIsAnEmptyMap) {
  const std::string text =
      formatStoredOffsets("arm", {"base", "tip"}, {std::nullopt, std::nullopt});
  const StoredOffsets read = loadStoredOffsetsFromString(text, "offsets.yaml", twoJoints());
  EXPECT_FALSE(read[0].has_value());
  EXPECT_FALSE(read[1].has_value());
}

TEST(StoredOffsets, AnotherRobotsFileIsRefused) {
  EXPECT_EQ(errorOf("robot: hand\noffsets_rad: {base: 0.1}\n"),
            "offsets.yaml:1: robot: the offsets of robot 'hand', not of 'arm'");
}

TEST(StoredOffsets, AnUnknownJointIsRefused) {
  EXPECT_EQ(errorOf("robot: arm\noffsets_rad:\n  base: 0.1\n  elbow: 0.2\n"),
            "offsets.yaml:4: offsets_rad.elbow: unknown key (expected one of: base, tip)");
}

TEST(StoredOffsets, ANonNumberIsRefused) {
  EXPECT_EQ(errorOf("robot: arm\noffsets_rad:\n  base: .nan\n"),
            "offsets.yaml:3: offsets_rad.base: must be a finite number, got '.nan'");
}

}  // namespace
}  // namespace skillsynth::hal
