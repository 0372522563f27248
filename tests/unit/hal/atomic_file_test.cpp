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

// prepare's outputs appear all or none (issue 9).
TEST(StagedFiles, NothingAppearsUnlessEveryFileIsComplete) {
  const auto dir = std::filesystem::temp_directory_path() / "skillsynth_staged_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  {
    StagedFiles files;
    files.stage((dir / "a.csv").string(), "a\n");
    EXPECT_THROW(files.stage((dir / "missing" / "b.csv").string(), "b\n"), std::runtime_error);
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));  // no a.csv, no temporary
  {
    StagedFiles files;
    files.stage((dir / "a.csv").string(), "a\n");
    const std::string png = files.stagePath((dir / "c.png").string());
    std::ofstream(png) << "png";
    EXPECT_FALSE(std::filesystem::exists(dir / "a.csv"));
    files.commit();
  }
  EXPECT_EQ(slurp(dir / "a.csv"), "a\n");
  EXPECT_EQ(slurp(dir / "c.png"), "png");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir),
                          std::filesystem::directory_iterator{}),
            2);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace skillsynth::base
