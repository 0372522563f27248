#include "skillsynth/host/dds/state_stats.hpp"

#include <algorithm>
#include <cmath>

#include "skillsynth/proto/Common.h"

namespace skillsynth::host::dds {

LatencyFigures latencyFigures(std::vector<std::int64_t> values_ns) {
  LatencyFigures f;
  f.count = values_ns.size();
  if (values_ns.empty()) {
    return f;
  }
  std::sort(values_ns.begin(), values_ns.end());
  const auto rank = [&](double p) {
    const auto n = static_cast<double>(values_ns.size());
    const auto i = static_cast<std::size_t>(std::ceil(p * n)) - 1;
    return static_cast<double>(values_ns[std::min(i, values_ns.size() - 1)]) * 1e-3;
  };
  f.p50_us = rank(0.50);
  f.p99_us = rank(0.99);
  f.max_us = static_cast<double>(values_ns.back()) * 1e-3;
  return f;
}

void StateStats::add(const State& s) {
  if (samples_ > 0 && s.cycle <= last_cycle_) {
    return;
  }
  if (samples_ > 0 && s.cycle > last_cycle_ + 1) {
    cycle_gaps_ += s.cycle - last_cycle_ - 1;
  }
  last_cycle_ = s.cycle;
  ++samples_;
  const std::uint32_t n = std::min<std::uint32_t>(s.joint_count, skillsynth_proto_MAX_JOINTS);
  if (s.safety_state == skillsynth_proto_SAFETY_STATE_ENABLED && s.setpoint_sequence != 0) {
    ++tracking_samples_;
    for (std::uint32_t j = 0; j < n; ++j) {
      const double e = s.reference_rad[j] - s.position_rad[j];
      tracking_sq_sum_ += e * e;
      tracking_max_rad_ = std::max(tracking_max_rad_, std::abs(e));
    }
    tracking_terms_ += n;
  }
  if (s.setpoint_sequence != 0 && s.setpoint_applied_ns != 0 &&
      seen_setpoints_.insert(s.setpoint_sequence).second) {
    apply_ns_.push_back(s.setpoint_applied_ns - s.setpoint_stamp_ns);
    if (s.setpoint_received_ns != 0) {
      transport_ns_.push_back(s.setpoint_received_ns - s.setpoint_stamp_ns);
    }
  }
}

double StateStats::trackingRmsRad() const noexcept {
  return tracking_terms_ == 0 ? 0.0
                              : std::sqrt(tracking_sq_sum_ / static_cast<double>(tracking_terms_));
}

nlohmann::json toJson(const LatencyFigures& f) {
  return {{"count", f.count}, {"p50_us", f.p50_us}, {"p99_us", f.p99_us}, {"max_us", f.max_us}};
}

nlohmann::json StateStats::toJson() const {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  return {{"state_samples", samples_},
          {"cycle_gaps", cycle_gaps_},
          {"tracking_samples", tracking_samples_},
          {"tracking_rms_rad", trackingRmsRad()},
          {"tracking_max_rad", tracking_max_rad_},
          {"tracking_rms_deg", trackingRmsRad() * kDeg},
          {"tracking_max_deg", tracking_max_rad_ * kDeg},
          {"setpoint_apply_latency", dds::toJson(applyLatency())},
          {"setpoint_transport_latency", dds::toJson(transportLatency())}};
}

}  // namespace skillsynth::host::dds
