// skillsynth-rt as a process on the mock HAL: a free-running run writes a
// report and a histogram, and bad input exits 2 with a message.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "test_dirs.hpp"

namespace {

// The program of this test's own build tree (test_dirs.hpp).
std::string binary() {
  return skillsynth::test::rtProgram();
}

struct ProcessResult {
  int status = -1;
  std::string err;
};

ProcessResult run(const std::string& args) {
  const std::filesystem::path err_file =
      std::filesystem::temp_directory_path() /
      ("skillsynth_rt_cli_test." + std::to_string(::getpid()) + ".err");
  const std::string cmd = binary() + " " + args + " >/dev/null 2>" + err_file.string();
  const int raw = std::system(cmd.c_str());
  ProcessResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(err_file);
  r.err.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return r;
}

std::string sourceArg() {
  // With the DDS comms thread built in, the built-in reference is --source reference.
  const std::filesystem::path help =
      std::filesystem::temp_directory_path() /
      ("skillsynth_rt_cli_help." + std::to_string(::getpid()) + ".txt");
  const std::string cmd = binary() + " --help >" + help.string() + " 2>&1";
  (void)std::system(cmd.c_str());
  std::ifstream in(help);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return text.find("--source") != std::string::npos ? "--source reference " : "";
}

TEST(SkillsynthRtCli, FreeRunSineReportsTrackingAndTiming) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::string report =
      (dir / ("skillsynth_rt_cli_test." + std::to_string(::getpid()) + ".json")).string();
  const std::string hist =
      (dir / ("skillsynth_rt_cli_test." + std::to_string(::getpid()) + ".hist")).string();
  const ProcessResult r =
      run("--robot config/gifu_hand.yaml --hal mock --mock-referenced " + sourceArg() +
          "--reference sine --interpolation linear --duration 4 --free-run "
          "--allow-non-rt --report " +
          report + " --histogram " + hist);
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(report);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("cycles").get<std::uint64_t>(), 2000U);
  EXPECT_EQ(j.at("clock"), "free_run");
  EXPECT_EQ(j.at("safety_state"), "ENABLED");
  EXPECT_EQ(j.at("fault"), "none");
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
  // Not under a sanitizer: its shadow memory is mapped lazily, and its first
  // touches on the RT thread are page faults no pre-faulting can avoid.
  EXPECT_EQ(j.at("rt_thread_minor_faults").get<std::int64_t>(), 0);
#endif
  ASSERT_EQ(j.at("tracking").size(), 16U);
  const nlohmann::json& thumb = j.at("tracking").at(0);
  EXPECT_EQ(thumb.at("joint"), "thumb_j1");
  // Against the interpolated reference the PD lag alone: well under a degree
  // RMS for a 0.2 rad, 0.5 Hz sine (the bench sine test states the bound).
  EXPECT_GT(thumb.at("rms_rad").get<double>(), 0.0);
  EXPECT_LT(thumb.at("rms_deg").get<double>(), 1.0);
  EXPECT_NEAR(thumb.at("rms_deg").get<double>(), thumb.at("rms_rad").get<double>() * 57.29578,
              1e-6);
  EXPECT_GT(j.at("compute").at("count").get<std::uint64_t>(), 0U);
  EXPECT_EQ(j.at("wakeup").at("count").get<std::uint64_t>(), 0U) << "no sleep in free run";
  EXPECT_GE(j.at("setpoints_sent").get<std::uint64_t>(), 119U);  // 30 Hz over 4 s
  std::ifstream h(hist);
  std::string first;
  std::getline(h, first);
  EXPECT_EQ(first, "# Histogram");
  std::remove(report.c_str());
  std::remove(hist.c_str());
}

TEST(SkillsynthRtCli, BadInputExitsTwoWithAMessage) {
  ProcessResult r = run("--hal serial --allow-non-rt");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--hal"), std::string::npos) << r.err;
  r = run("--reference square");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--reference"), std::string::npos) << r.err;
  r = run("--duration 0");
  EXPECT_EQ(r.status, 2);
  r = run("--robot /nonexistent/robot.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("/nonexistent/robot.yaml"), std::string::npos) << r.err;
}

TEST(SkillsynthRtCli, HelpExitsZero) {
  EXPECT_EQ(run("--help").status, 0);
}

}  // namespace

namespace {

// Starts skillsynth-rt in the background, sends `sig` once its report says it
// is ENABLED (polled from its stderr summary is not possible: wait a fixed
// settle time bounded by the run's own duration), waits for it, returns the
// exit status and the report.
struct SignalledRun {
  int status = -1;
  nlohmann::json report;
};

SignalledRun runAndSignal(const std::string& args, int sig, double after_s) {
  const std::filesystem::path report =
      std::filesystem::temp_directory_path() /
      ("skillsynth_rt_cli_signal." + std::to_string(::getpid()) + ".json");
  std::filesystem::remove(report);
  const pid_t child = ::fork();
  if (child == 0) {
    const std::string cmd = "exec " + binary() + " " + args + " --report " + report.string() +
                            " >/dev/null 2>/dev/null";
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  SignalledRun r;
  if (child < 0) {
    return r;
  }
  ::usleep(static_cast<useconds_t>(after_s * 1e6));
  ::kill(child, sig);
  int raw = 0;
  ::waitpid(child, &raw, 0);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(report);
  if (in) {
    r.report = nlohmann::json::parse(in, nullptr, false);
  }
  return r;
}

}  // namespace

// SIGTERM in the middle of a run that drives the plant: the signal is taken
// in one place, the RT thread's last cycle writes the safe outputs, the HAL
// is stopped, and the run reports it (the old code left the last output on
// the actuators and had no such report).
TEST(SkillsynthRtCli, SigtermEndsWithTheSafeOutputsOnTheActuators) {
  const SignalledRun r = runAndSignal(
      "--robot config/gifu_hand.yaml --hal mock --mock-referenced --source reference "
      "--reference sine "
      "--duration 60 --allow-non-rt",
      SIGTERM, 1.5);
  EXPECT_EQ(r.status, 0);
  ASSERT_TRUE(r.report.is_object()) << "no report written";
  EXPECT_EQ(r.report.value("stop_signal", 0), SIGTERM);
  EXPECT_TRUE(r.report.value("final_safe_cycle", false));
  EXPECT_TRUE(r.report.value("final_outputs_safe", false));
  // It was driving when stopped; a fault (seen once, under a full ctest beside
  // two searches) is said with its kind and the loop's overruns.
  EXPECT_EQ(r.report.value("safety_state", ""), "ENABLED")
      << "fault " << r.report.value("fault", "") << " (joint " << r.report.value("fault_joint", -1)
      << "), " << r.report.value("overruns", 0) << " overruns, wake-up "
      << r.report.value("wakeup", nlohmann::json::object()).dump();
}
