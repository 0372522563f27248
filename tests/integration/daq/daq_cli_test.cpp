// skillsynth-rt --hal daq as a process: a description without a layout is bad
// input (exit 2 naming the field), boards that are not there fail the start
// (exit 1 naming the device), both before any cycle runs.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "test_dirs.hpp"

namespace {

struct ProcessResult {
  int status = -1;
  std::string err;
};

ProcessResult run(const std::string& args) {
  const std::filesystem::path err_file = std::filesystem::temp_directory_path() /
                                         ("daq_cli_test." + std::to_string(::getpid()) + ".err");
  const std::string cmd = std::string(skillsynth::test::rtProgram()) + " " + args +
                          " >/dev/null 2>" + err_file.string();
  const int raw = std::system(cmd.c_str());
  ProcessResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(err_file);
  r.err.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  std::filesystem::remove(err_file);
  return r;
}

TEST(DaqCli, MissingBoardFailsTheStartNamingTheDevice) {
  if (::access("/dev/comedi0", F_OK) == 0) {
    GTEST_SKIP() << "/dev/comedi0 exists here";
  }
  const ProcessResult r =
      run("--robot config/gifu_hand.yaml --hal daq --source reference --auto-enable --duration 0.1 "
          "--allow-non-rt");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("hal daq did not start: /dev/comedi0: comedi_open failed"),
            std::string::npos)
      << r.err;
}

TEST(DaqCli, DescriptionWithoutLayoutIsBadInput) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("daq_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ifstream in("config/gifu_hand.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text = std::regex_replace(text, std::regex("\ndaq: gifu_hand_daq.yaml\n"), "\n");
  std::ofstream((dir / "robot.yaml").string()) << text;
  const ProcessResult r =
      run("--robot " + (dir / "robot.yaml").string() +
          " --hal daq --source reference --auto-enable --duration 0.1 --allow-non-rt");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("robot.yaml: daq: missing"), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

}  // namespace
