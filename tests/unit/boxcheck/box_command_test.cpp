// skillsynth-rt --check-box as a user runs it: on this machine (its verdict
// and exit status agree), on a fake ready box (exit 0), with the Comedi boards
// of --hal daq missing (exit 1), and on bad input (exit 2).

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "fake_box.hpp"
#include "test_dirs.hpp"

namespace {

struct RtRun {
  int status = -1;
  std::string out;
};

RtRun runRt(const std::string& args) {
  const std::string cmd = std::string("'") + skillsynth::test::rtProgram() + "' " + args + " 2>&1";
  RtRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) {
    return r;
  }
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) {
    r.out.append(buf, n);
  }
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string robot() {
  return std::string(std::getenv("SKILLSYNTH_SOURCE_DIR")) + "/config/gifu_hand.yaml";
}

}  // namespace

TEST(BoxCommand, ThisMachineJsonVerdictAndExitStatusAgree) {
  const RtRun r = runRt("--check-box --json --robot '" + robot() + "'");
  const nlohmann::json j = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << r.out;
  EXPECT_EQ(j["checks"][0]["name"], "rt_kernel");
  const int fails = j["counts"]["fail"].get<int>();
  EXPECT_EQ(j["ok"].get<bool>(), fails == 0);
  EXPECT_EQ(r.status, fails > 0 ? 1 : 0) << r.out;
  // gifu_hand.yaml describes both backends: can0 and the three comedi boards are checked.
  EXPECT_NE(r.out.find("\"can:can0\""), std::string::npos);
  EXPECT_NE(r.out.find("\"comedi:analog_out\""), std::string::npos);
}

TEST(BoxCommand, ReadyFakeBoxPasses) {
  skillsynth::test::FakeBox box("cmd_ready");
  box.ready();
  const RtRun r = runRt("--check-box --hal mock --cpu 2 --box-root '" + box.root() + "' --robot '" +
                        robot() + "'");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("cpu 2, rt_priority 80, service user skillsynth"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("box check: 0 FAIL, 0 WARN"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("comedi:"), std::string::npos) << "--hal mock checks no boards";
}

TEST(BoxCommand, MissingComediBoardsOfHalDaqFail) {
  skillsynth::test::FakeBox box("cmd_daq");
  box.ready();
  const RtRun r = runRt("--check-box --hal daq --cpu 2 --box-root '" + box.root() + "' --robot '" +
                        robot() + "'");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("OK   comedi:counters"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("FAIL comedi:analog_in"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no /dev/comedi1 (device analog_in)"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("can:can0"), std::string::npos) << "--hal daq checks no CAN";
}

TEST(BoxCommand, BadInputIsExit2) {
  EXPECT_EQ(runRt("--check-box --robot /nonexistent/robot.yaml").status, 2);
  EXPECT_EQ(runRt("--check-box --check-config --robot '" + robot() + "'").status, 2);
}
