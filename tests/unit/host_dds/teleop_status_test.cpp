// TeleopStatus as the console receives it: the counters under teleop's own
// names, the phase by name, the failure text bounded by its field.

#include "skillsynth/host/dds/teleop_status.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace skillsynth::host::dds {
namespace {

TEST(TeleopStatusJson, CarriesEveryCounterPhaseAndLatency) {
  TeleopStatus s{};
  std::strcpy(s.robot_id, "gifu_hand");
  s.phase = skillsynth_proto_TELEOP_FAILED;
  s.fingers = 3;
  s.frames = 174;
  s.lost_frames = 7;
  s.late_frames = 4;
  s.tip_occluded = 11;
  s.jumps = 1;
  s.extrapolated = 30;
  s.held = 12;
  s.frame_rate_hz = 29.0;
  s.received_to_applied = {1250.5, 2390.0, 4000.0};
  s.ik_per_frame = {10.5, 54.0, 90.0};
  std::memset(s.failure, 'x', sizeof(s.failure));  // not terminated: the field bounds it
  const nlohmann::json j = teleopStatusToJson(s);
  EXPECT_EQ(j["robot"], "gifu_hand");
  EXPECT_EQ(j["phase"], "failed");
  EXPECT_EQ(j["fingers"], 3);
  EXPECT_EQ(j["frames"], 174);
  EXPECT_EQ(j["lost_frames"], 7);
  EXPECT_EQ(j["late_frames"], 4);
  EXPECT_EQ(j["tip_occluded"], 11);
  EXPECT_EQ(j["jumps"], 1);
  EXPECT_EQ(j["extrapolated"], 30);
  EXPECT_EQ(j["held"], 12);
  EXPECT_EQ(j["unreachable"], 0);
  EXPECT_DOUBLE_EQ(j["frame_rate_hz"].get<double>(), 29.0);
  EXPECT_DOUBLE_EQ(j["received_to_applied"]["p99_us"].get<double>(), 2390.0);
  EXPECT_DOUBLE_EQ(j["ik_per_frame"]["p50_us"].get<double>(), 10.5);
  EXPECT_EQ(j["failure"].get<std::string>().size(), sizeof(s.failure));
}

TEST(TeleopStatusJson, NamesEachPhaseAndAnUnknownOne) {
  EXPECT_STREQ(teleopPhaseName(skillsynth_proto_TELEOP_WAITING), "waiting");
  EXPECT_STREQ(teleopPhaseName(skillsynth_proto_TELEOP_STREAMING), "streaming");
  EXPECT_STREQ(teleopPhaseName(skillsynth_proto_TELEOP_DONE), "done");
  EXPECT_STREQ(teleopPhaseName(skillsynth_proto_TELEOP_FAILED), "failed");
  EXPECT_STREQ(teleopPhaseName(9), "unknown");
}

}  // namespace
}  // namespace skillsynth::host::dds
