#pragma once
// The preparation swap-improve found, carried in the tape it writes: one
// comment line "# swap-improve: alpha A, sigma2 S s^2, K kernels/s, loop
// blend B s[, kicks off][, ...]" beside the keyframes' "# swap-search
// params:" line ("kicks off", session 12: prepared without kicks, as
// swap-improve --no-kicks searched and judged it; lines without it, every
// tape before, are prepared with them). The
// keyframes (with their kicks) are the tape itself; the speed-up and the
// smoothing are prepare's, so a bench that plays the tape with prepare's
// defaults plays another skill. The numbers are written to round-trip
// exactly: the system is chaotic, and the last digit of alpha can decide a
// marginal run.

#include <optional>
#include <string>

#include "skillsynth/host/physics/playback_lead_in.hpp"
#include "skillsynth/host/recording.hpp"
#include "skillsynth/host/traj/prepare.hpp"

namespace skillsynth::host::physics {

inline constexpr const char* kImprovedPreparationComment = "swap-improve: ";

/// The comment (without '# ') for prepare options `p`: speed-up, sigma^2,
/// kernels per second and loop blend, at full precision, "kicks off" when
/// p.kicks is false, and "lead-in L s from R" when `lead_in` is active.
[[nodiscard]] std::string improvedPreparationComment(const traj::PrepareOptions& p,
                                                     const PlaybackLeadIn& lead_in = {});

/// What a tape's swap-improve line says about how to play it: its
/// preparation and the playback's lead-in (none unless the line says so).
struct ImprovedPlayback {
  traj::PrepareOptions prepare;
  PlaybackLeadIn lead_in;
};

/// The prepare options of `tape`'s swap-improve line: looped, sped up and
/// smoothed as written (kicks false after "kicks off"), every other option
/// prepare's default. nullopt if the tape has no such line; InputError naming
/// `name` and the field if it is malformed.
[[nodiscard]] std::optional<traj::PrepareOptions> improvedPreparation(const Recording& tape,
                                                                      const std::string& name);

/// improvedPreparation and the line's lead-in (InputError naming the field
/// `lead-in` if it is malformed or out of range).
[[nodiscard]] std::optional<ImprovedPlayback> improvedPlayback(const Recording& tape,
                                                               const std::string& name);

}  // namespace skillsynth::host::physics
