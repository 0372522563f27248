#pragma once
// Writes a LatencyHistogram in the text format of rt-tests cyclictest's `-h`
// option (one thread), so the tools that plot cyclictest histograms read ours:
//
//   # Histogram
//   000000 000000          "%06d %06lu": bin in us, count
//   ...
//   # Total: 000000096     values inside the histogram (overflows excluded)
//   # Min Latencies: 00042 whole us, over all values
//   # Avg Latencies: 00162
//   # Max Latencies: 02237
//   # Histogram Overflows: 00004
//   # Histogram Overflow at cycle number:
//   # Thread 0: 00078 00087 ...
//
// Format read from cyclictest 2.40 output (`cyclictest -m -i 2000 -h 200 -l 100 -q`).

#include <cstddef>
#include <ostream>
#include <string>

#include "skillsynth/rt/latency_histogram.hpp"

namespace skillsynth::rt {

/// Writes `histogram` with bins 0 .. bins-1 (values in higher bins are
/// reported as overflows, as cyclictest `-h bins` would). Non-RT.
void writeCyclictestHistogram(std::ostream& out, const LatencyHistogram& histogram,
                              std::size_t bins = kLatencyBins);

/// Writes the histogram to `path` through a temporary file and a rename, so a
/// failed run never leaves half a file. Non-RT; throws std::runtime_error
/// naming the path on failure.
void writeCyclictestHistogramFile(const std::string& path, const LatencyHistogram& histogram,
                                  std::size_t bins = kLatencyBins);

}  // namespace skillsynth::rt
