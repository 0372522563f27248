#pragma once
// A synthetic ball-swap-like recording (`skillsynth synth-demo`, issue 5): the
// embedded default and the tests need a Gifu Hand performance with the
// features `prepare` works on, without a real operator.
//
// Non-RT only.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "skillsynth/host/recording.hpp"

namespace skillsynth::host::traj {

/// The 16 Gifu Hand III actuators in the project's fixed order: thumb_j1..4,
/// then f_abd, f_prox, f_mid for f in index, middle, ring, little.
inline constexpr std::array<std::string_view, 16> kGifuActuators = {
    "thumb_j1",  "thumb_j2",   "thumb_j3",    "thumb_j4",   "index_abd", "index_prox",
    "index_mid", "middle_abd", "middle_prox", "middle_mid", "ring_abd",  "ring_prox",
    "ring_mid",  "little_abd", "little_prox", "little_mid"};

inline constexpr double kSynthRateHz = 30.0;  ///< the study's mocap rate
inline constexpr double kSynthSwapS = 7.5;    ///< one swap, as the operator did it
inline constexpr double kSynthIdleS = 1.0;    ///< rest after the swap
inline constexpr double kSynthKickDeg = 8.0;  ///< kick jump, well above the 4.5 deg threshold

struct SyntheticSwap {
  /// t, then the 16 actuators in degrees (`index_prox_deg`), with a header
  /// comment saying it is synthetic and how it was made.
  Recording recording;
  /// Where the three kicks were planted: (joint column, sample).
  std::vector<std::array<Eigen::Index, 2>> planted_kicks;
  /// First sample of the rest posture (t = kSynthSwapS); from here on every
  /// per-sample change is below 0.1 deg.
  Eigen::Index idle_start_sample = 0;
};

/// Smooth finger motion (three harmonics of the swap period under a sin^2
/// envelope, a phase shift from finger to finger), operator tremor while
/// moving, bounded mocap noise everywhere, three kicks, then the idle part.
/// The same seed gives the same recording on every platform (own uniform
/// and noise generation on std::mt19937_64, whose output the standard fixes).
[[nodiscard]] SyntheticSwap synthesizeBallSwap(std::uint64_t seed);

}  // namespace skillsynth::host::traj
