#include "skillsynth/host/streaming_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace skillsynth::host {
namespace {

// monitor --csv (issue 9): memory stays bounded whatever the length, the
// text is on disk up to the last flush, the target appears only at the end.
TEST(StreamingFile, BoundedBufferOnDiskAsItGoesRenamedAtTheEnd) {
  const auto dir = std::filesystem::temp_directory_path() / "skillsynth_streaming_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "m.csv").string();
  const std::string row(100, 'x');
  {
    StreamingFile f(path, 4096);
    for (int i = 0; i < 10000; ++i) {  // 1 MB through a 4 KiB buffer
      f.append(row);
      ASSERT_LT(f.buffered(), 4096U);
    }
    EXPECT_EQ(f.bytesWritten() + f.buffered(), 1'000'000U);
    EXPECT_EQ(std::filesystem::file_size(f.partPath()), f.bytesWritten());
    EXPECT_FALSE(std::filesystem::exists(path));
    f.finish();
  }
  EXPECT_EQ(std::filesystem::file_size(path), 1'000'000U);
  EXPECT_FALSE(std::filesystem::exists(path + ".part"));
  {
    StreamingFile g((dir / "killed.csv").string(), 4096);
    g.append("abc\n");
  }  // no finish: what was appended is in the .part file
  EXPECT_EQ(std::filesystem::file_size(dir / "killed.csv.part"), 4U);
  EXPECT_FALSE(std::filesystem::exists(dir / "killed.csv"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace skillsynth::host
