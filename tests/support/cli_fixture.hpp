#pragma once
// Runs the `skillsynth` program as a process in a fresh temporary directory:
// the fixture of the host CLI tests (exit status, stdout, stderr as a user
// sees them).

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "test_dirs.hpp"

namespace skillsynth::test {

struct CommandResult {
  int status = -1;
  std::string out;
  std::string err;
};

class CliFixture : public ::testing::Test {
 protected:
  /// `tag` names the temporary directories of one test program.
  explicit CliFixture(std::string tag) : tag_(std::move(tag)) {}

  void SetUp() override {
    namespace fs = std::filesystem;
    const char* bin = std::getenv("SKILLSYNTH_BINARY_DIR");
    exe_ = bin != nullptr ? (fs::path(bin) / "host" / "cli" / "skillsynth").string()
                          : std::string(skillsynth::test::hostProgram());
    ASSERT_TRUE(fs::exists(exe_)) << exe_;
    dir_ = fs::temp_directory_path() /
           (tag_ + "_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  CommandResult run(const std::string& args) const {
    const std::string err_file = (dir_ / "stderr.txt").string();
    const std::string cmd = "'" + exe_ + "' " + args + " 2>'" + err_file + "'";
    CommandResult r;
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
    std::ifstream e(err_file);
    std::stringstream s;
    s << e.rdbuf();
    r.err = s.str();
    return r;
  }
  [[nodiscard]] std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return path(name);
  }

  std::string tag_;
  std::string exe_;
  std::filesystem::path dir_;
};

}  // namespace skillsynth::test
