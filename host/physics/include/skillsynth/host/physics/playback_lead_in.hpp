#pragma once
// A soft start for looped playback (session 13): the tape's phase advances at
// a rate ramping linearly from `from_rate` (r0) to 1 over the first `seconds`
// (L) of tape time, then the loop plays as without it, L (1 - r0) / 2 behind:
//   phase(t) = r0 t + (1 - r0) t^2 / (2 L)   for 0 <= t < L,
//   phase(t) = t - L (1 - r0) / 2            for t >= L.
// Why: every fast tape so far starts at full speed from balls lying still,
// and loses the large metal and Styrofoam pairs in its second cycle; a
// robot arm's trajectory is ramped up the same way. The phase is continuous
// and its slope (the rate) too, so the gait is the tape's own, only slower at
// first. A playback option of the bench, not prepare's: the prepared tape
// stays the loop that was searched and judged (bench_run.hpp).

#include <cstddef>

namespace skillsynth::host::physics {

struct PlaybackLeadIn {
  double seconds = 0.0;    ///< L, tape time the rate ramps over, s (0: none)
  double from_rate = 1.0;  ///< r0, the rate at t = 0, in (0, 1] (1: none)
  /// Whether the phase differs from the tape time at all: a lead-in of 0 s
  /// or from rate 1 plays the tape as without one (bit-identical).
  [[nodiscard]] bool active() const { return seconds > 0.0 && from_rate < 1.0; }
};

/// Throws std::invalid_argument naming the field ("lead-in seconds" or
/// "lead-in from rate") unless 0 <= seconds <= 600 and 0 < from_rate <= 1,
/// both finite.
void checkLeadIn(const PlaybackLeadIn& lead_in);

/// The tape's phase at tape time t_s, s (t_s itself before the tape starts,
/// t_s < 0, and without an active lead-in). `lead_in` checked.
[[nodiscard]] double leadInPhaseS(const PlaybackLeadIn& lead_in, double t_s) noexcept;

/// How far the loop lags the tape time once the ramp is over, s:
/// L (1 - r0) / 2.
[[nodiscard]] double leadInLagS(const PlaybackLeadIn& lead_in) noexcept;

/// The setpoint at a phase between two samples of a looped tape:
/// (1 - weight) * samples[first] + weight * samples[second].
struct TapeBlend {
  std::size_t first = 0;
  std::size_t second = 0;  ///< first + 1, wrapped: the loop's next sample
  double weight = 0.0;     ///< of `second`, in [0, 1)
};

/// The blend of a looped tape of `n` samples `interval_s` apart at phase
/// `phase_s` (>= 0): sample floor(phase / interval) mod n and the next one,
/// linearly, so a slowed stream is no staircase for the RT interpolator.
[[nodiscard]] TapeBlend tapeBlendAt(double phase_s, double interval_s, std::size_t n) noexcept;

}  // namespace skillsynth::host::physics
