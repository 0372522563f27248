#pragma once
// `skillsynth record`: the time each state sample is recorded at. The
// controller's cycle count times its period gives exact times (the stamps
// carry the RT thread's wake-up jitter); a cycle that is not after the last
// one taken is a repeat (a late duplicate, a restarted stream) and is skipped.

#include <cstdint>
#include <optional>

namespace skillsynth::cli {

class RecordClock {
 public:
  /// `period_s` > 0: times from cycle counts; 0 (not announced): from the
  /// stamps.
  explicit RecordClock(double period_s) : period_s_(period_s) {}

  /// The time of a sample since the first one taken (s), or nullopt for a
  /// repeat. The first sample taken is at 0.
  [[nodiscard]] std::optional<double> timeOf(std::uint64_t cycle, std::int64_t stamp_ns);

 private:
  double period_s_;
  bool started_ = false;
  std::uint64_t first_cycle_ = 0;
  std::int64_t first_ns_ = 0;
  std::uint64_t last_cycle_ = 0;
};

}  // namespace skillsynth::cli
