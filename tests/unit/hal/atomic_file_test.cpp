#include "skillsynth/base/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace skillsynth::base {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AtomicFile, ReplacesTheTargetAndLeavesNoTemporary) {
  const auto dir = std::filesystem::temp_directory_path() / "skillsynth_atomic_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto path = dir / "f.txt";
  writeFileAtomically(path.string(), "first\n");
  writeFileAtomically(path.string(), "second\n");
  EXPECT_EQ(slurp(path), "second\n");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir),
                          std::filesystem::directory_iterator{}),
            1);
  std::filesystem::remove_all(dir);
}

TEST(AtomicFile, MissingDirectoryFailsWithThePath) {
  const std::string path = "/nonexistent_skillsynth_dir/f.txt";
  try {
    writeFileAtomically(path, "x");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0U) << e.what();
  }
}

}  // namespace
}  // namespace skillsynth::base
