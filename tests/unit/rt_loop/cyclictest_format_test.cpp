#include "skillsynth/rt/cyclictest_format.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace skillsynth::rt {
namespace {

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    out.push_back(l);
  }
  return out;
}

TEST(CyclictestFormat, MatchesCyclictestHistogramLayout) {
  auto h = std::make_unique<LatencyHistogram>();
  h->record(83'200, 0);
  h->record(86'900, 1);
  h->record(86'100, 2);
  h->record(2'237'000, 3);  // beyond the 200 bins written: an overflow
  std::ostringstream out;
  writeCyclictestHistogram(out, *h, 200);
  const std::vector<std::string> l = lines(out.str());
  ASSERT_EQ(l.size(), 1U + 200U + 7U);
  EXPECT_EQ(l[0], "# Histogram");
  EXPECT_EQ(l[1], "000000 000000");
  EXPECT_EQ(l[1 + 83], "000083 000001");
  EXPECT_EQ(l[1 + 86], "000086 000002");
  EXPECT_EQ(l[200], "000199 000000");
  EXPECT_EQ(l[201], "# Total: 000000003");
  EXPECT_EQ(l[202], "# Min Latencies: 00083");
  // (83.2 + 86.9 + 86.1 + 2237) / 4 = 623.3 -> 623, truncated as cyclictest does.
  EXPECT_EQ(l[203], "# Avg Latencies: 00623");
  EXPECT_EQ(l[204], "# Max Latencies: 02237");
  EXPECT_EQ(l[205], "# Histogram Overflows: 00001");
  EXPECT_EQ(l[206], "# Histogram Overflow at cycle number:");
  // Cycle numbers are kept only for values beyond the full 10000 us range.
  EXPECT_EQ(l[207], "# Thread 0: # 00001 others");
}

TEST(CyclictestFormat, FileIsWrittenWholeAndListsOverflowCycles) {
  auto h = std::make_unique<LatencyHistogram>();
  h->record(1'000, 0);
  h->record(15'000'000, 42);
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::string path = (dir / "skillsynth_cyclictest_format_test.hist").string();
  writeCyclictestHistogramFile(path, *h, 10);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const std::vector<std::string> l = lines(text.str());
  ASSERT_EQ(l.size(), 18U);
  EXPECT_EQ(l[2], "000001 000001");
  EXPECT_EQ(l[11], "# Total: 000000001");
  EXPECT_EQ(l[17], "# Thread 0: 00042");
  std::remove(path.c_str());
}

TEST(CyclictestFormat, UnwritablePathThrowsNamingIt) {
  auto h = std::make_unique<LatencyHistogram>();
  try {
    writeCyclictestHistogramFile("/nonexistent-dir/x.hist", *h);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.hist"), std::string::npos);
  }
}

}  // namespace
}  // namespace skillsynth::rt
