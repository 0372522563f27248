#pragma once
// Figures a host computes from the JointState stream: tracking error while
// ENABLED, and the setpoint path latency per applied setpoint (host publish ->
// RT apply, and its DDS-only part publish -> comms-thread receive). All stamps
// are CLOCK_MONOTONIC of one machine, so the differences are meaningful only
// when host and controller run on the same machine. Non-RT.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <unordered_set>
#include <vector>

#include "skillsynth/host/dds/endpoints.hpp"

namespace skillsynth::host::dds {

/// p50/p99/max of a set of durations.
struct LatencyFigures {
  std::size_t count = 0;
  double p50_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
};

/// Percentiles (nearest rank) of `values_ns`, reported in microseconds.
[[nodiscard]] LatencyFigures latencyFigures(std::vector<std::int64_t> values_ns);

class StateStats {
 public:
  /// Accounts one state sample (duplicates of a cycle are ignored).
  void add(const State& state);

  [[nodiscard]] std::size_t samples() const noexcept { return samples_; }
  /// Samples in ENABLED that tracked a setpoint (the tracking figures' base).
  [[nodiscard]] std::size_t trackingSamples() const noexcept { return tracking_samples_; }
  /// RMS over joints and samples of reference - position, rad.
  [[nodiscard]] double trackingRmsRad() const noexcept;
  /// Largest |reference - position| of any joint, rad.
  [[nodiscard]] double trackingMaxRad() const noexcept { return tracking_max_rad_; }
  /// Setpoints seen applied; their latencies.
  [[nodiscard]] LatencyFigures applyLatency() const { return latencyFigures(apply_ns_); }
  [[nodiscard]] LatencyFigures transportLatency() const { return latencyFigures(transport_ns_); }
  /// Cycles missing between consecutive samples (decimation or lost samples).
  [[nodiscard]] std::uint64_t cycleGaps() const noexcept { return cycle_gaps_; }

  [[nodiscard]] nlohmann::json toJson() const;

 private:
  std::size_t samples_ = 0;
  std::size_t tracking_samples_ = 0;
  double tracking_sq_sum_ = 0.0;
  std::size_t tracking_terms_ = 0;
  double tracking_max_rad_ = 0.0;
  std::uint64_t last_cycle_ = 0;
  std::uint64_t cycle_gaps_ = 0;
  std::unordered_set<std::uint64_t> seen_setpoints_;
  std::vector<std::int64_t> apply_ns_;
  std::vector<std::int64_t> transport_ns_;
};

[[nodiscard]] nlohmann::json toJson(const LatencyFigures& f);

}  // namespace skillsynth::host::dds
