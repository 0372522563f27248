// The `can:` section: the shipped descriptions load with their figures, and
// bad input is refused naming file, line and field.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "skillsynth/can/bus_load_report.hpp"
#include "skillsynth/can/can_config_loader.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"

namespace skillsynth::can {
namespace {

std::filesystem::path configPath(const std::string& name) {
  const char* src = std::getenv("SKILLSYNTH_SOURCE_DIR");
  return std::filesystem::path(src != nullptr ? src : ".") / "config" / name;
}

std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The ur5 description with its `can:` section replaced by `can`.
std::string ur5With(const std::string& can) {
  std::string text = readText(configPath("ur5.yaml"));
  const std::size_t begin = text.find("\ncan:\n");
  const std::size_t end = text.find("\nkinematics:");
  EXPECT_NE(begin, std::string::npos);
  return text.substr(0, begin) + "\n" + can + text.substr(end);
}

std::string errorOf(const std::string& text) {
  const hal::RobotConfig robot = hal::loadRobotConfigFromString(text, "test.yaml");
  try {
    (void)loadCanConfigFromString(text, "test.yaml", robot);
  } catch (const hal::ConfigError& e) {
    return e.what();
  }
  return "";
}

const std::string kDrives = R"(    drives:
      - {actuator: shoulder_pan, node_id: 1, bus: a}
      - {actuator: shoulder_lift, node_id: 2, bus: a}
      - {actuator: elbow, node_id: 3, bus: a}
      - {actuator: wrist_1, node_id: 4, bus: b}
      - {actuator: wrist_2, node_id: 5, bus: b}
      - {actuator: wrist_3, node_id: 6, bus: b}
)";

TEST(CanConfig, Ur5AndUr10HaveSixDrivesOnTwoBuses) {
  for (const char* name : {"ur5.yaml", "ur10.yaml"}) {
    const hal::RobotConfig robot = hal::loadRobotConfig(configPath(name));
    const CanConfig c = loadCanConfig(configPath(name), robot);
    ASSERT_TRUE(c.has_cia402) << name;
    ASSERT_EQ(c.cia402.drives.size(), 6U);
    ASSERT_EQ(c.buses.size(), 2U);
    EXPECT_EQ(c.cia402.drives[2].actuator, "elbow");
    EXPECT_EQ(c.cia402.drives[2].node_id, 3);
    EXPECT_EQ(c.cia402.drives[3].bus_index, 1U);
    EXPECT_EQ(c.cia402.mode, DriveMode::kCyclicSyncTorque);
    const auto loads = busLoadReports(c, robot);
    ASSERT_EQ(loads.size(), 2U);
    EXPECT_NEAR(loads[0].load.load, 0.3777, 1e-9) << name;  // see bus_load_test
    EXPECT_NEAR(loads[1].load.load, 0.3777, 1e-9) << name;
  }
}

TEST(CanConfig, GifuPackedLayout) {
  const hal::RobotConfig robot = hal::loadRobotConfig(configPath("gifu_hand.yaml"));
  const CanConfig c = loadCanConfig(configPath("gifu_hand.yaml"), robot);
  ASSERT_TRUE(c.has_packed);
  EXPECT_EQ(c.packed.command_base_id, 0x210U);
  EXPECT_EQ(c.packed.feedback_base_id, 0x310U);
  EXPECT_EQ(c.packed.current_base_id, 0U);
  const auto loads = busLoadReports(c, robot);
  ASSERT_EQ(loads.size(), 1U);
  EXPECT_NEAR(loads[0].load.load, 0.54, 1e-9);
}

TEST(CanConfig, GifuWithCurrentFramesIsRefusedWithTheFigures) {
  std::string text = readText(configPath("gifu_hand.yaml"));
  const std::string from = "current_base_id: 0\n";
  text.replace(text.find(from), from.size(), "current_base_id: 0x320\n");
  const std::string e = errorOf(text);
  // 12 frames * 135 bits = 1620 bits per 2 ms at 1 Mbit/s.
  EXPECT_NE(e.find("worst-case load 0.81"), std::string::npos) << e;
  EXPECT_NE(e.find("1620 bits per 2 ms"), std::string::npos) << e;
  EXPECT_NE(e.find("max_bus_load 0.7"), std::string::npos) << e;
}

TEST(CanConfig, SixDrivesOnOneBusAreRefused) {
  std::string drives = kDrives;
  for (std::size_t p; (p = drives.find("bus: b")) != std::string::npos;) {
    drives.replace(p, 6, "bus: a");
  }
  const std::string e =
      errorOf(ur5With("can:\n  buses:\n    - {name: a, interface: can0}\n"
                      "  cia402:\n" +
                      drives));
  // 55 + 6 * 95 + 6 * 135 + 6 * 65 / 50 + 65 / 10 = 1449.3 bits: 0.725.
  EXPECT_NE(e.find("worst-case load 0.725"), std::string::npos) << e;
  EXPECT_NE(e.find("1449.3 bits"), std::string::npos) << e;
  EXPECT_NE(e.find("test.yaml:"), std::string::npos) << e;
}

TEST(CanConfig, BadInputNamesTheField) {
  const std::string buses =
      "can:\n  buses:\n    - {name: a, interface: can0}\n    - {name: b, interface: can1}\n";
  EXPECT_NE(errorOf(ur5With(buses + "  cia402:\n    nodes: []\n" + kDrives))
                .find("can.cia402.nodes: unknown key"),
            std::string::npos);
  std::string dup = kDrives;
  dup.replace(dup.find("node_id: 2"), 10, "node_id: 1");
  EXPECT_NE(
      errorOf(ur5With(buses + "  cia402:\n" + dup)).find("node 1 already used by shoulder_pan"),
      std::string::npos);
  std::string missing = kDrives;
  missing.erase(missing.find("      - {actuator: wrist_3"));
  EXPECT_NE(
      errorOf(ur5With(buses + "  cia402:\n" + missing)).find("actuator 'wrist_3' has no drive"),
      std::string::npos);
  std::string nobus = kDrives;
  nobus.replace(nobus.find("bus: b"), 6, "bus: c");
  EXPECT_NE(errorOf(ur5With(buses + "  cia402:\n" + nobus)).find("no bus named 'c'"),
            std::string::npos);
  std::string badnode = kDrives;
  badnode.replace(badnode.find("node_id: 6"), 10, "node_id: 0x80");
  EXPECT_NE(errorOf(ur5With(buses + "  cia402:\n" + badnode))
                .find("drives[5].node_id: must be in [1, 127], got 128"),
            std::string::npos);
  EXPECT_NE(
      errorOf(ur5With(buses + "  cia402:\n    mode: position\n" + kDrives)).find("needs 'torque'"),
      std::string::npos);
  EXPECT_NE(errorOf(ur5With(buses + "  cia402:\n    consumer_heartbeat_s: 0.01\n" + kDrives))
                .find("must be longer than controller_heartbeat_s"),
            std::string::npos);
  const std::string e = errorOf(ur5With("can:\n  buses: []\n"));
  EXPECT_NE(e.find("can.buses: must be a non-empty list"), std::string::npos) << e;
}

TEST(CanConfig, DescriptionWithoutCanSectionIsAnError) {
  const hal::RobotConfig robot = hal::loadRobotConfig(configPath("iiwa7.yaml"));
  try {
    (void)loadCanConfig(configPath("iiwa7.yaml"), robot);
    FAIL() << "no can: section accepted";
  } catch (const hal::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no CAN set-up"), std::string::npos) << e.what();
  }
}

TEST(CanConfig, AMissingOrNonRegularFileIsNamedWithTheReason) {
  const hal::RobotConfig robot = hal::loadRobotConfig(configPath("ur5.yaml"));
  const auto errorFor = [&](const std::filesystem::path& p) -> std::string {
    try {
      (void)loadCanConfig(p, robot);
    } catch (const hal::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(errorFor("no/such/ur5.yaml"), "no/such/ur5.yaml: cannot open: no such file");
  const std::filesystem::path dir = configPath("");
  EXPECT_EQ(errorFor(dir), dir.string() + ": not a regular file");
}

}  // namespace
}  // namespace skillsynth::can
