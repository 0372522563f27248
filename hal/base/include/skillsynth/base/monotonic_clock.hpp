#pragma once
// The one clock both sides read: CLOCK_MONOTONIC in nanoseconds. Setpoint
// stamps, RT deadlines, comms timeouts and the mock's late-cycle injection
// all use it, so their values compare. Any thread, RT included (a vDSO call:
// no system call, no allocation).

#include <time.h>  // NOLINT(modernize-deprecated-headers): clock_gettime is POSIX

#include <cstdint>

namespace skillsynth::base {

inline constexpr std::int64_t kNsPerS = 1'000'000'000;

/// CLOCK_MONOTONIC now, ns.
[[nodiscard]] inline std::int64_t monotonicNs() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

}  // namespace skillsynth::base
