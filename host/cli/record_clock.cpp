#include "record_clock.hpp"

namespace skillsynth::cli {

std::optional<double> RecordClock::timeOf(std::uint64_t cycle, std::int64_t stamp_ns) {
  if (started_ && cycle <= last_cycle_) {
    return std::nullopt;
  }
  if (!started_) {
    started_ = true;
    first_cycle_ = cycle;
    first_ns_ = stamp_ns;
  }
  last_cycle_ = cycle;
  return period_s_ > 0.0 ? static_cast<double>(cycle - first_cycle_) * period_s_
                         : static_cast<double>(stamp_ns - first_ns_) * 1e-9;
}

}  // namespace skillsynth::cli
