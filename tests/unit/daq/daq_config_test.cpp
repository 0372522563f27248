// The `daq:` layout: the Gifu Hand's file loads as written, and every kind of
// mistake is refused with file:line, the field and what is wrong.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "daq_test_support.hpp"

namespace skillsynth::drivers::daq {
namespace {

using ::testing::HasSubstr;

class DaqConfigTest : public ::testing::Test {
 protected:
  hal::RobotConfig robot_ = test::gifuRobot();

  // The message of loading `text`, which must fail.
  std::string errorOf(const std::string& text) {
    try {
      (void)loadDaqConfigFromString(text, "layout.yaml", robot_);
    } catch (const hal::ConfigError& e) {
      return e.what();
    }
    ADD_FAILURE() << "accepted:\n" << text;
    return {};
  }
  std::string layout() { return test::oneBoardLayout(robot_, true); }
  std::string replaced(const std::string& from, const std::string& to) {
    std::string t = layout();
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  }
};

TEST_F(DaqConfigTest, GifuLayoutLoadsThroughTheInclude) {
  const DaqConfig c = test::gifuDaq(robot_);
  ASSERT_EQ(c.devices.size(), 3U);
  EXPECT_EQ(c.devices[0].path, "/dev/comedi0");
  EXPECT_EQ(c.devices[2].name, "analog_out");
  ASSERT_EQ(c.counters.size(), 16U);
  ASSERT_EQ(c.adc.size(), 16U);
  ASSERT_EQ(c.dac.size(), 16U);
  EXPECT_THAT(c.source_file, HasSubstr("gifu_hand_daq.yaml"));
  // index_prox is the sixth actuator and the sixth channel of every group.
  EXPECT_EQ(robot_.actuators[5].name, "index_prox");
  EXPECT_EQ(c.counters[5].channel, 5U);
  EXPECT_EQ(c.counters[5].device, 0U);
  EXPECT_EQ(c.adc[5].device, 1U);
  EXPECT_EQ(c.adc[5].aref, Aref::kDifferential);
  EXPECT_EQ(c.dac[5].device, 2U);
  EXPECT_EQ(c.dac[5].subdevice, 1U);
  EXPECT_EQ(c.dac[5].aref, Aref::kGround);
  EXPECT_EQ(c.safe_v, 0.0);
  ASSERT_TRUE(c.watchdog.has_value());
  EXPECT_EQ(c.watchdog->subdevice, 2U);
  EXPECT_TRUE(std::regex_search(c.adc[5].where, std::regex(R"(gifu_hand_daq\.yaml:\d+$)")))
      << c.adc[5].where;
}

TEST_F(DaqConfigTest, ChannelsMapToActuatorsByJointNameWhateverTheListOrder) {
  std::string t = layout();
  // Swap the first two counter entries: thumb_j2 on channel 0, thumb_j1 on 1.
  t = std::regex_replace(t, std::regex(R"(\{joint: thumb_j1, channel: 0\})"),
                         "{joint: X, channel: 1}", std::regex_constants::format_first_only);
  t = std::regex_replace(t, std::regex(R"(\{joint: thumb_j2, channel: 1\})"),
                         "{joint: thumb_j2, channel: 0}", std::regex_constants::format_first_only);
  t = std::regex_replace(t, std::regex("joint: X"), "joint: thumb_j1");
  const DaqConfig c = loadDaqConfigFromString(t, "layout.yaml", robot_);
  EXPECT_EQ(c.counters[0].channel, 1U);
  EXPECT_EQ(c.counters[1].channel, 0U);
  EXPECT_EQ(c.adc[0].channel, 0U);
}

TEST_F(DaqConfigTest, EntryOverridesTheGroupDefault) {
  std::string t = layout();
  const std::size_t adc = t.find("adc:");
  const std::string from = "{joint: thumb_j3, channel: 2}";
  t.replace(t.find(from, adc), from.size(),
            "{joint: thumb_j3, channel: 9, range: 2, aref: common, subdevice: 4}");
  t.replace(t.find("{joint: index_abd, channel: 4}", adc), 30, "{joint: index_abd, channel: 2}");
  const DaqConfig c = loadDaqConfigFromString(t, "layout.yaml", robot_);
  EXPECT_EQ(c.adc[2].channel, 9U);
  EXPECT_EQ(c.adc[2].range, 2U);
  EXPECT_EQ(c.adc[2].aref, Aref::kCommon);
  EXPECT_EQ(c.adc[2].subdevice, 4U);
  EXPECT_EQ(c.adc[3].range, 0U);  // the group's
  EXPECT_EQ(c.adc[3].aref, Aref::kDifferential);
  EXPECT_EQ(c.adc[3].subdevice, 1U);
  EXPECT_EQ(c.counters[2].channel, 2U);
}

TEST_F(DaqConfigTest, RangeOnACounterIsAnUnknownKey) {
  const std::string e = errorOf(replaced("    - {joint: thumb_j3, channel: 2}",
                                         "    - {joint: thumb_j3, channel: 2, range: 1}"));
  EXPECT_THAT(e, HasSubstr("layout.yaml:"));
  EXPECT_THAT(e, HasSubstr("counters.channels[2]"));
  EXPECT_THAT(e, HasSubstr("range"));
}

TEST_F(DaqConfigTest, MissingActuatorIsNamed) {
  const std::string e = errorOf(replaced("    - {joint: little_mid, channel: 15}\n", ""));
  EXPECT_THAT(e, HasSubstr("counters.channels"));
  EXPECT_THAT(e, HasSubstr("no channel for actuator 'little_mid'"));
}

TEST_F(DaqConfigTest, ActuatorListedTwiceIsRefusedWithTheFirstPlace) {
  const std::string e =
      errorOf(replaced("{joint: thumb_j2, channel: 1}", "{joint: thumb_j1, channel: 1}"));
  EXPECT_THAT(e, HasSubstr("actuator 'thumb_j1' is listed twice (first at layout.yaml:"));
}

TEST_F(DaqConfigTest, UnknownJointAndUnknownDeviceAreRefused) {
  EXPECT_THAT(errorOf(replaced("{joint: thumb_j2,", "{joint: thumb_j9,")),
              HasSubstr("'thumb_j9' is not an actuator of gifu_hand"));
  EXPECT_THAT(errorOf(replaced("adc:\n  device: board", "adc:\n  device: borad")),
              HasSubstr("adc.device: no device named 'borad' in devices"));
}

TEST_F(DaqConfigTest, TwoSignalsOnOneChannelAreRefused) {
  const std::string e = errorOf(
      replaced("dac:\n  device: board\n  subdevice: 2", "dac:\n  device: board\n  subdevice: 1"));
  EXPECT_THAT(e, HasSubstr("D/A channel at layout.yaml:"));
  EXPECT_THAT(e, HasSubstr("/dev/comedi7 subdevice 1 channel 0) is already the A/D channel at"));
}

TEST_F(DaqConfigTest, BadValuesAreRefusedWithTheirField) {
  EXPECT_THAT(errorOf(replaced("aref: differential", "aref: diff")),
              HasSubstr("adc.aref: must be ground, common, differential or other, got 'diff'"));
  EXPECT_THAT(errorOf(replaced("mode: quadrature_x4", "mode: quadrature_x2")),
              HasSubstr("counters.mode: must be quadrature_x4"));
  EXPECT_THAT(errorOf(replaced("safe_v: 0.0", "safe_v: 12.0")),
              HasSubstr("dac.safe_v: is outside actuator 'thumb_j1' output range"));
  EXPECT_THAT(errorOf(replaced("subdevice: 1\n  range: 0", "subdevice: 1\n  range: 256")),
              HasSubstr("adc.range: must be in 0..255, got 256"));
  EXPECT_THAT(errorOf(replaced("subdevice: 3, channel: 5}", "subdevice: 3, channel: 32}")),
              HasSubstr("watchdog.channel: must be in 0..31, got 32"));
  EXPECT_THAT(errorOf(replaced("  safe_v: 0.0\n", "")), HasSubstr("dac.safe_v: missing"));
  EXPECT_THAT(errorOf(layout() + "extra: 1\n"), HasSubstr("extra"));
}

TEST_F(DaqConfigTest, MissingSubdeviceSaysWhereItMayBeGiven) {
  const std::string e =
      errorOf(replaced("adc:\n  device: board\n  subdevice: 1\n", "adc:\n  device: board\n"));
  EXPECT_THAT(e, HasSubstr("adc.channels[0].subdevice: missing (give it in the entry or for the "
                           "whole adc)"));
}

TEST_F(DaqConfigTest, SyntaxErrorNamesTheLine) {
  const std::string e = errorOf("devices:\n  - {name: a, path: /dev/x\n");
  EXPECT_THAT(e, HasSubstr("layout.yaml:"));
  EXPECT_THAT(e, HasSubstr("YAML syntax error"));
}

TEST_F(DaqConfigTest, RobotWithoutDaqSectionIsRefused) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("daq_cfg_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ifstream in(test::sourceDir() / "config" / "gifu_hand.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text = std::regex_replace(text, std::regex("\ndaq: gifu_hand_daq.yaml\n"), "\n");
  std::ofstream(dir / "robot.yaml") << text;
  const hal::RobotConfig robot = hal::loadRobotConfig(dir / "robot.yaml");
  try {
    (void)loadDaqConfig(robot);
    ADD_FAILURE() << "accepted a description without daq";
  } catch (const hal::ConfigError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("robot.yaml: daq: missing"));
  }
  // An include that does not exist names the included file.
  text += "daq: nowhere.yaml\n";
  std::ofstream(dir / "robot.yaml") << text;
  try {
    (void)loadDaqConfig(hal::loadRobotConfig(dir / "robot.yaml"));
    ADD_FAILURE() << "accepted a missing include";
  } catch (const hal::ConfigError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("nowhere.yaml: cannot open: no such file"));
  }
  std::filesystem::remove_all(dir);
}

TEST_F(DaqConfigTest, InlineSectionNamesTheRobotFileAndDaqPath) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("daq_inl_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ifstream in(test::sourceDir() / "config" / "gifu_hand.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string section = "daq:\n";
  std::string l = replaced("aref: differential", "aref: sideways");
  for (std::size_t p = 0, q; p < l.size(); p = q + 1) {
    q = l.find('\n', p);
    section += "  " + l.substr(p, q - p) + "\n";
  }
  text = std::regex_replace(text, std::regex("\ndaq: gifu_hand_daq.yaml\n"), "\n" + section);
  std::ofstream(dir / "robot.yaml") << text;
  try {
    (void)loadDaqConfig(hal::loadRobotConfig(dir / "robot.yaml"));
    ADD_FAILURE() << "accepted a bad aref";
  } catch (const hal::ConfigError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("robot.yaml:"));
    EXPECT_THAT(std::string(e.what()), HasSubstr("daq.adc.aref: must be ground"));
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace skillsynth::drivers::daq
