#include "skillsynth/rt/cyclictest_format.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <sstream>

#include "skillsynth/base/atomic_file.hpp"

namespace skillsynth::rt {
namespace {

void printTo(std::ostream& out, const char* format, auto... args) {
  char line[64];
  const int n = std::snprintf(line, sizeof line, format, args...);
  out.write(line, std::min<std::streamsize>(n, static_cast<std::streamsize>(sizeof line) - 1));
}

}  // namespace

void writeCyclictestHistogram(std::ostream& out, const LatencyHistogram& histogram,
                              std::size_t bins) {
  bins = std::min(bins, kLatencyBins);
  std::uint64_t inside = 0;
  out << "# Histogram\n";
  for (std::size_t i = 0; i < bins; ++i) {
    inside += histogram.bin(i);
    printTo(out, "%06zu %06" PRIu64 "\n", i, histogram.bin(i));
  }
  const std::uint64_t overflows = histogram.count() - inside;
  // cyclictest prints whole microseconds, truncated.
  const std::uint64_t avg_us =
      histogram.count() == 0 ? 0U : histogram.sumNs() / histogram.count() / 1000U;
  printTo(out, "# Total: %09" PRIu64 "\n", inside);
  printTo(out, "# Min Latencies: %05" PRIu64 "\n", histogram.minNs() / 1000U);
  printTo(out, "# Avg Latencies: %05" PRIu64 "\n", avg_us);
  printTo(out, "# Max Latencies: %05" PRIu64 "\n", histogram.maxNs() / 1000U);
  printTo(out, "# Histogram Overflows: %05" PRIu64 "\n", overflows);
  out << "# Histogram Overflow at cycle number:\n# Thread 0:";
  // Cycle numbers are only kept for values beyond the full bin range; a
  // narrower `bins` than kLatencyBins lists those we have.
  const std::uint64_t kept = std::min<std::uint64_t>(histogram.overflows(), kOverflowCyclesKept);
  for (std::uint64_t i = 0; i < kept; ++i) {
    printTo(out, " %05" PRIu64, histogram.overflowCycles()[i]);
  }
  if (overflows > kept) {
    printTo(out, " # %05" PRIu64 " others", overflows - kept);
  }
  out << "\n";
}

void writeCyclictestHistogramFile(const std::string& path, const LatencyHistogram& histogram,
                                  std::size_t bins) {
  std::ostringstream text;
  writeCyclictestHistogram(text, histogram, bins);
  base::writeFileAtomically(path, text.str());
}

}  // namespace skillsynth::rt
