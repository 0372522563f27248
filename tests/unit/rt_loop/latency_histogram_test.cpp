#include "skillsynth/rt/latency_histogram.hpp"

#include <gtest/gtest.h>

#include <memory>

namespace skillsynth::rt {
namespace {

TEST(LatencyHistogram, EmptyHistogramReportsZeros) {
  auto h = std::make_unique<LatencyHistogram>();
  const LatencyStats s = h->stats();
  EXPECT_EQ(s.count, 0U);
  EXPECT_EQ(s.max_us, 0.0);
  EXPECT_EQ(h->percentileUs(0.99), 0.0);
  EXPECT_EQ(h->minNs(), 0U);
}

TEST(LatencyHistogram, BinsTruncateToWholeMicrosecondsLikeCyclictest) {
  auto h = std::make_unique<LatencyHistogram>();
  h->record(999, 0);   // 0.999 us -> bin 0
  h->record(1000, 1);  // bin 1
  h->record(1999, 2);  // bin 1
  h->record(-50, 3);   // negative counts as 0
  EXPECT_EQ(h->bin(0), 2U);
  EXPECT_EQ(h->bin(1), 2U);
  EXPECT_EQ(h->minNs(), 0U);
  EXPECT_EQ(h->maxNs(), 1999U);
  EXPECT_DOUBLE_EQ(h->stats().avg_us, (999.0 + 1000.0 + 1999.0 + 0.0) / 4.0 / 1000.0);
}

TEST(LatencyHistogram, PercentilesFromAKnownDistribution) {
  auto h = std::make_unique<LatencyHistogram>();
  // 1000 values: 10..19 us, 100 each, then replace the top one by a 250 us outlier.
  for (int v = 10; v < 20; ++v) {
    for (int k = 0; k < 100; ++k) {
      h->record(static_cast<std::int64_t>(v) * 1000 + 400, 0);
    }
  }
  h->record(250'000, 1);  // 1001 values
  const LatencyStats s = h->stats();
  EXPECT_EQ(s.count, 1001U);
  // rank ceil(0.5 * 1001) = 501 -> bin 15 (values 10..14 fill ranks 1..500).
  EXPECT_EQ(s.p50_us, 15.0);
  // rank ceil(0.99 * 1001) = 991 -> bin 19.
  EXPECT_EQ(s.p99_us, 19.0);
  // rank ceil(0.999 * 1001) = 1000 -> bin 19; rank 1001 is the outlier.
  EXPECT_EQ(s.p999_us, 19.0);
  EXPECT_EQ(h->percentileUs(1.0), 250.0);
  EXPECT_DOUBLE_EQ(s.max_us, 250.0);
  EXPECT_DOUBLE_EQ(s.min_us, 10.4);
  const LatencySummary summary = h->summary();
  EXPECT_EQ(summary.p50_us, 15.0);
  EXPECT_EQ(summary.p99_us, 19.0);
  EXPECT_DOUBLE_EQ(summary.max_us, 250.0);
}

TEST(LatencyHistogram, OverflowsKeepTheExactMaxAndTheirCycleNumbers) {
  auto h = std::make_unique<LatencyHistogram>();
  h->record(5'000, 0);
  h->record(static_cast<std::int64_t>(kLatencyBins) * 1000, 7);  // first overflow value
  h->record(12'345'678, 9);
  EXPECT_EQ(h->overflows(), 2U);
  EXPECT_EQ(h->overflowCycles()[0], 7U);
  EXPECT_EQ(h->overflowCycles()[1], 9U);
  EXPECT_DOUBLE_EQ(h->maxUs(), 12345.678);
  // p99 of 3 values is rank 3: in the overflow bin, so the exact max.
  EXPECT_DOUBLE_EQ(h->percentileUs(0.99), 12345.678);
  EXPECT_EQ(h->percentileUs(0.3), 5.0);
}

TEST(LatencyHistogram, ResetClearsEverything) {
  auto h = std::make_unique<LatencyHistogram>();
  h->record(3'000, 0);
  h->record(20'000'000, 1);
  h->reset();
  EXPECT_EQ(h->count(), 0U);
  EXPECT_EQ(h->overflows(), 0U);
  EXPECT_EQ(h->bin(3), 0U);
  EXPECT_EQ(h->maxNs(), 0U);
}

}  // namespace
}  // namespace skillsynth::rt
