// `skillsynth home` against skillsynth-rt --hal mock over loopback DDS
// (issue 20): the Gifu mock starts unreferenced, enable is refused with the
// reason, `home` references every joint on its hard stop (a line per joint,
// --json summary, --save writes the offsets atomically), and only then is
// enable accepted. About 25 s: the whole hand homes in real time.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "dds_fixture.hpp"
#include "process_log.hpp"
#include "skillsynth/hal/stored_offsets.hpp"

namespace skillsynth::test {
namespace {

TEST_F(DdsFixture, HomeReferencesTheUnreferencedMockAndOnlyThenEnableIsAccepted) {
  mock_referenced_ = false;
  ASSERT_NO_FATAL_FAILURE(startController(151));
  const std::string domain = std::to_string(domain_id_);

  const auto refused = command(skillsynth_proto_COMMAND_ENABLE);
  ASSERT_TRUE(refused.acknowledged);
  EXPECT_FALSE(refused.accepted);
  EXPECT_EQ(refused.reason, "not_referenced");
  ASSERT_TRUE(refused.status);
  EXPECT_EQ(refused.status->referenced_mask, 0U);

  // A joint name the robot does not have: bad input, nothing sent.
  ChildProcess bad(
      {cli_binary_, "home", "--robot", config_.name, "--joints", "index_tip", "--domain", domain},
      logPath("home_bad"));
  const auto bad_rc = bad.wait(std::chrono::seconds(20));
  ASSERT_TRUE(bad_rc.has_value());
  EXPECT_EQ(*bad_rc, 2);

  const std::string offsets = binary_dir_ + "/tests/integration/dds/home_offsets.yaml";
  std::filesystem::remove(offsets);
  const std::string out = logPath("home");
  ChildProcess home({cli_binary_, "home", "--robot", config_.name, "--domain", domain, "--json",
                     "--save", offsets},
                    out);
  const auto rc = home.wait(std::chrono::seconds(90));
  ASSERT_TRUE(rc.has_value()) << "home did not end; see " << out;
  ASSERT_EQ(*rc, 0) << slurp(out);
  const nlohmann::json j = lastJson(out);
  ASSERT_TRUE(j.is_object()) << "no JSON in " << out;
  EXPECT_EQ(j["result"], "homed");
  EXPECT_EQ(j["state"], "DISABLED");
  EXPECT_TRUE(j["all_referenced"].get<bool>());
  ASSERT_EQ(j["joints"].size(), jointCount());
  for (const auto& joint : j["joints"]) {
    EXPECT_EQ(joint["phase"], "done") << joint.dump();
    EXPECT_TRUE(joint["referenced"].get<bool>()) << joint.dump();
  }
  // The saved file is this robot's, one offset per joint, as the status has them.
  const hal::StoredOffsets saved = hal::loadStoredOffsets(offsets, config_);
  for (std::size_t i = 0; i < jointCount(); ++i) {
    ASSERT_TRUE(saved[i].has_value()) << config_.actuators[i].name;
    EXPECT_DOUBLE_EQ(*saved[i], j["joints"][i]["offset_rad"].get<double>());
  }
  std::printf("home: %.1f s for %zu joints over DDS\n", j["duration_s"].get<double>(),
              jointCount());

  const auto enabled = command(skillsynth_proto_COMMAND_ENABLE);
  ASSERT_TRUE(enabled.acknowledged);
  EXPECT_TRUE(enabled.accepted) << enabled.reason;
}

}  // namespace
}  // namespace skillsynth::test
