#pragma once
// Latency statistics in fixed memory: a histogram of 1 us bins, an overflow
// bin, and the exact minimum, maximum and sum. The RT thread records one value
// per cycle; percentiles are computed from the bins. Binning follows
// rt-tests cyclictest: the value is truncated to whole microseconds and a
// value >= the bin count goes to the overflow bin (cyclictest.c, `-h`).

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "skillsynth/rt/controller_channels.hpp"

namespace skillsynth::rt {

/// Number of 1 us bins: 0 .. 9999 us are binned, anything longer overflows.
inline constexpr std::size_t kLatencyBins = 10000;
/// Cycle numbers of the first overflows kept for the cyclictest report.
inline constexpr std::size_t kOverflowCyclesKept = 64;

/// Summary of one histogram, microseconds (percentiles at 1 us resolution,
/// min/avg/max exact).
struct LatencyStats {
  std::uint64_t count = 0;      ///< values recorded (binned + overflows)
  std::uint64_t overflows = 0;  ///< values >= kLatencyBins us
  double min_us = 0.0;
  double avg_us = 0.0;
  double p50_us = 0.0;
  double p99_us = 0.0;
  double p999_us = 0.0;
  double max_us = 0.0;
};

class LatencyHistogram {
 public:
  /// Clears every bin. Any thread, while no other thread uses the histogram.
  void reset() noexcept { *this = LatencyHistogram{}; }

  /// RT thread. Records one value in ns (negative values count as 0); `cycle`
  /// is kept for the first overflows.
  void record(std::int64_t value_ns, std::uint64_t cycle) noexcept {
    const std::uint64_t ns = value_ns < 0 ? 0U : static_cast<std::uint64_t>(value_ns);
    const std::uint64_t us = ns / 1000U;
    if (us < kLatencyBins) {
      ++bins_[us];
    } else {
      if (overflows_ < kOverflowCyclesKept) {
        overflow_cycles_[overflows_] = cycle;
      }
      ++overflows_;
    }
    ++count_;
    sum_ns_ += ns;
    if (ns < min_ns_) {
      min_ns_ = ns;
    }
    if (ns > max_ns_) {
      max_ns_ = ns;
    }
  }

  /// Smallest value v (us, bin resolution) such that at least `fraction` of
  /// the values are <= v's bin; the exact max when that falls in the overflow
  /// bin; 0 when empty. Cost grows with the answer (a scan from bin 0 that
  /// stops early), so on the RT thread it is cheap while latencies are small.
  [[nodiscard]] double percentileUs(double fraction) const noexcept {
    if (count_ == 0) {
      return 0.0;
    }
    const double wanted = fraction * static_cast<double>(count_);
    auto rank = static_cast<std::uint64_t>(wanted);
    if (static_cast<double>(rank) < wanted) {
      ++rank;  // ceil
    }
    if (rank == 0) {
      rank = 1;
    }
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < kLatencyBins; ++i) {
      seen += bins_[i];
      if (seen >= rank) {
        return static_cast<double>(i);
      }
    }
    return maxUs();
  }

  /// p50/p99/max for the status snapshot. RT-safe (see percentileUs).
  [[nodiscard]] LatencySummary summary() const noexcept {
    return LatencySummary{percentileUs(0.50), percentileUs(0.99), maxUs()};
  }

  /// Full statistics for the report. Any thread once recording has stopped.
  [[nodiscard]] LatencyStats stats() const noexcept {
    LatencyStats s;
    s.count = count_;
    s.overflows = overflows_;
    if (count_ == 0) {
      return s;
    }
    s.min_us = static_cast<double>(min_ns_) / 1000.0;
    s.avg_us = static_cast<double>(sum_ns_) / static_cast<double>(count_) / 1000.0;
    s.p50_us = percentileUs(0.50);
    s.p99_us = percentileUs(0.99);
    s.p999_us = percentileUs(0.999);
    s.max_us = maxUs();
    return s;
  }

  [[nodiscard]] std::uint64_t count() const noexcept { return count_; }
  [[nodiscard]] std::uint64_t overflows() const noexcept { return overflows_; }
  /// Values in bin `us` (0 <= us < kLatencyBins).
  [[nodiscard]] std::uint64_t bin(std::size_t us) const noexcept { return bins_[us]; }
  [[nodiscard]] std::uint64_t minNs() const noexcept { return count_ == 0 ? 0U : min_ns_; }
  [[nodiscard]] std::uint64_t maxNs() const noexcept { return max_ns_; }
  [[nodiscard]] std::uint64_t sumNs() const noexcept { return sum_ns_; }
  [[nodiscard]] double maxUs() const noexcept { return static_cast<double>(max_ns_) / 1000.0; }
  /// Cycle numbers of the first min(overflows, kOverflowCyclesKept) overflows.
  [[nodiscard]] const std::array<std::uint64_t, kOverflowCyclesKept>& overflowCycles()
      const noexcept {
    return overflow_cycles_;
  }

 private:
  std::array<std::uint64_t, kLatencyBins> bins_{};
  std::array<std::uint64_t, kOverflowCyclesKept> overflow_cycles_{};
  std::uint64_t count_ = 0;
  std::uint64_t overflows_ = 0;
  std::uint64_t sum_ns_ = 0;
  std::uint64_t min_ns_ = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t max_ns_ = 0;
};

}  // namespace skillsynth::rt
