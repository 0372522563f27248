// skillsynth-rt --hal can and skillsynth-drive-sim as processes: the
// in-process emulated drives track the built-in sine, --check-config prints
// the bus load, a missing interface exits 1 naming it, bad input exits 2.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "test_dirs.hpp"

namespace {

struct ProcessResult {
  int status = -1;
  std::string out;
  std::string err;
};

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

ProcessResult run(const std::string& binary, const std::string& args) {
  const auto base = std::filesystem::temp_directory_path() /
                    ("skillsynth_can_cli_test." + std::to_string(::getpid()));
  const std::string out = base.string() + ".out";
  const std::string err = base.string() + ".err";
  const int raw = std::system((binary + " " + args + " >" + out + " 2>" + err).c_str());
  ProcessResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

const std::string kRt = skillsynth::test::rtProgram();
const std::string kSim = skillsynth::test::driveSimProgram();

TEST(CanCli, EmulatedUr5DrivesTrackTheBuiltInSine) {
  const ProcessResult r =
      run(kRt,
          "--robot config/ur5.yaml --hal can --can-sim --reference sine "
          "--interpolation linear --free-run --duration 5 --allow-non-rt --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["hal"], "can");
  EXPECT_EQ(j["safety_state"], "ENABLED");
  EXPECT_EQ(j["hal_read_errors"], 0);
  EXPECT_EQ(j["cycles"], 2500);
  // The same bound the mock bench holds the UR5 to (elbow, 0.2 rad at 0.5 Hz
  // through a 30 Hz stream): a few hundredths of a radian.
  EXPECT_LT(j["tracking_rms_max_rad"].get<double>(), 0.03) << r.out;
  EXPECT_GT(j["tracking_samples"].get<int>(), 2000);
}

TEST(CanCli, CheckConfigPrintsTheWorstCaseLoadOfEveryBus) {
  const ProcessResult r = run(kRt, "--robot config/ur5.yaml --check-config --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["can"]["buses"].size(), 2U);
  EXPECT_NEAR(j["can"]["buses"][0]["load"].get<double>(), 0.3777, 1e-9);
  EXPECT_NEAR(j["can"]["buses"][1]["bits_per_cycle"].get<double>(), 755.4, 1e-9);
  EXPECT_EQ(j["can"]["profile"], "cia402");
  EXPECT_NE(r.err.find("bus arm_a (can0): worst-case load 0.378, 755.4 bits per 2 ms cycle at "
                       "1000000 bit/s"),
            std::string::npos)
      << r.err;
}

TEST(CanCli, CheckConfigRefusesAnOverloadedBusWithExit2) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("skillsynth_can_cli_test." + std::to_string(::getpid()) + ".yaml");
  std::string text = slurp("config/gifu_hand.yaml");
  text.replace(text.find("current_base_id: 0\n"), 19, "current_base_id: 0x320\n");
  std::ofstream(path) << text;
  const ProcessResult r = run(kRt, "--robot " + path.string() + " --check-config --json");
  std::filesystem::remove(path);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("worst-case load 0.81"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["ok"], false);
}

TEST(CanCli, AMissingInterfaceExitsOneNamingIt) {
  const ProcessResult r =
      run(kRt,
          "--robot config/ur5.yaml --hal can --can-iface skillsynth_nx0 "
          "--can-iface skillsynth_nx1 --reference step --auto-enable --duration 1 "
          "--allow-non-rt");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("skillsynth_nx0"), std::string::npos) << r.err;
  const ProcessResult sim = run(kSim,
                                "--robot config/ur5.yaml --bus skillsynth_nx0 "
                                "--bus skillsynth_nx1 --duration 0.1");
  EXPECT_EQ(sim.status, 1) << sim.err;
  EXPECT_NE(sim.err.find("skillsynth_nx0"), std::string::npos) << sim.err;
}

TEST(CanCli, BadUsageExitsTwo) {
  EXPECT_EQ(run(kRt, "--robot config/iiwa7.yaml --hal can --can-sim --duration 1").status, 2);
  EXPECT_EQ(run(kRt, "--robot config/ur5.yaml --hal mock --can-sim").status, 2);
  EXPECT_EQ(run(kSim, "--robot config/ur5.yaml --bus vcan0").status, 2);  // one bus for two
  EXPECT_EQ(run(kSim, "--robot config/ur5.yaml --emcy nosuchjoint@1").status, 2);
  EXPECT_EQ(run(kSim, "--help").status, 0);
}

}  // namespace
