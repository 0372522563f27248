#pragma once
// A per-writer rate limit as a generic cell rate algorithm (GCRA, the ATM
// Forum's virtual-scheduling form of a token bucket): one atomic "theoretical
// arrival time" per writer, so Cyclone's delivery threads (the topic filters)
// and the comms thread may all call it without a lock. noexcept, no allocation.

#include <algorithm>
#include <atomic>
#include <cstdint>

namespace skillsynth::rt::comms {

/// Rate and burst of one limit, in the form the algorithm uses.
struct RateLimit {
  std::int64_t interval_ns = 1'000'000;  ///< 1 / sustained rate
  std::int64_t tolerance_ns =
      31'000'000;  ///< (burst - 1) * interval: how far ahead a burst may run

  /// `rate_hz` > 0, `burst` >= 1.
  [[nodiscard]] static RateLimit of(double rate_hz, std::uint32_t burst) noexcept {
    RateLimit l;
    l.interval_ns = std::max<std::int64_t>(1, static_cast<std::int64_t>(1e9 / rate_hz));
    l.tolerance_ns =
        l.interval_ns * static_cast<std::int64_t>(std::max<std::uint32_t>(burst, 1) - 1);
    return l;
  }
};

class RateLimiter {
 public:
  /// Any thread. True when one more sample at `now_ns` (CLOCK_MONOTONIC) fits
  /// the limit; then it is accounted. False: over the rate, not accounted.
  [[nodiscard]] bool tryAdmit(std::int64_t now_ns, const RateLimit& limit) noexcept {
    std::int64_t tat = tat_ns_.load(std::memory_order_relaxed);
    for (;;) {
      const std::int64_t start = std::max(tat, now_ns);
      if (start - now_ns > limit.tolerance_ns) {
        return false;
      }
      if (tat_ns_.compare_exchange_weak(tat, start + limit.interval_ns,
                                        std::memory_order_relaxed)) {
        return true;
      }
    }
  }

 private:
  std::atomic<std::int64_t> tat_ns_{0};
};

}  // namespace skillsynth::rt::comms
