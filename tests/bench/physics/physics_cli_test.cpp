// The physics bench as a user runs it: skillsynth-rt on --hal mujoco, and
// `skillsynth swap-bench` in its short form (one condition, a few seconds of
// simulated time), its JSON and trace interface, and its bad-input exits.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "../../support/cli_fixture.hpp"
#include "skillsynth/host/recording.hpp"

namespace {

using skillsynth::test::CommandResult;

class PhysicsCli : public skillsynth::test::CliFixture {
 protected:
  PhysicsCli() : CliFixture("skillsynth_physics_cli") {}
  CommandResult runRt(const std::string& args) const {
    const std::string err = path("rt.err");
    const std::string cmd = std::string(SKILLSYNTH_RT_BINARY) + " " + args + " >'" +
                            path("rt.out") + "' 2>'" + err + "'";
    const int raw = std::system(cmd.c_str());
    CommandResult r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    std::ifstream e(err);
    std::stringstream s;
    s << e.rdbuf();
    r.err = s.str();
    std::ifstream o(path("rt.out"));
    std::stringstream so;
    so << o.rdbuf();
    r.out = so.str();
    return r;
  }
};

TEST_F(PhysicsCli, SkillsynthRtRunsTheControllerAgainstTheMujocoHand) {
  const CommandResult r = runRt(
      "--robot config/gifu_hand.yaml --hal mujoco --mujoco-model config/gifu_hand_mujoco.xml "
      "--source reference --reference sine --interpolation linear --duration 3 --free-run "
      "--allow-non-rt --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("hal"), "mujoco");
  EXPECT_EQ(j.at("cycles").get<std::uint64_t>(), 1500U);
  EXPECT_EQ(j.at("safety_state"), "ENABLED");
  EXPECT_EQ(j.at("fault"), "none");
  EXPECT_TRUE(j.at("final_outputs_safe").get<bool>());
  ASSERT_EQ(j.at("tracking").size(), 16U);
  for (const auto& joint : j.at("tracking")) {
    // A 0.2 rad, 0.5 Hz sine through the PD and the motor model, with the
    // trial's armature: a few degrees at most, and not zero.
    EXPECT_GT(joint.at("rms_rad").get<double>(), 1e-4) << joint.at("joint");
    EXPECT_LT(joint.at("max_deg").get<double>(), 5.0) << joint.at("joint");
  }
}

TEST_F(PhysicsCli, SkillsynthRtNamesAMissingModel) {
  const CommandResult r = runRt("--hal mujoco --mujoco-model " + path("none.xml") +
                                " --source reference --free-run --duration 1 --allow-non-rt");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("none.xml"), std::string::npos) << r.err;
}

}  // namespace
