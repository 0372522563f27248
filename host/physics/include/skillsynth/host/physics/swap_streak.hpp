#pragma once
// Target B of issue 16, checkable from a run's counted swaps
// (swap_detector.hpp's events, which stop at a drop): the longest run of
// consecutive swaps, and the most swaps in any window of a given length
// (the study's "20 consecutive swaps in 60 s"). Non-RT host code.

#include <vector>

#include "skillsynth/host/physics/swap_detector.hpp"

namespace skillsynth::host::physics {

struct SwapStreak {
  int swaps = 0;         ///< consecutive swaps, none more than max_gap_s after the one before
  double start_s = 0.0;  ///< the first one's time (0 without a swap)
  double end_s = 0.0;    ///< the last one's
};

/// The longest run of consecutive swaps in which each follows the one before
/// within `max_gap_s` (a longer gap is a swap missed: the balls stalled). The
/// events end at a drop, so no streak holds one. The earliest of equally long
/// streaks. `events` in time order.
[[nodiscard]] SwapStreak longestStreak(const std::vector<SwapEvent>& events, double max_gap_s);

struct SwapWindow {
  int swaps = 0;          ///< swaps counted at t in [start_s, start_s + window_s)
  double start_s = 0.0;   ///< the earliest window holding that many
  double window_s = 0.0;  ///< the window's length: window_s asked, or the run's if shorter
};

/// Swaps counted at t in [from_s, to_s).
[[nodiscard]] int swapsBetween(const std::vector<SwapEvent>& events, double from_s, double to_s);

/// The most swaps in any window [s, s + window_s) inside the run
/// [0, run_end_s] (s from 0 to run_end_s - window_s; the whole run when it is
/// shorter than the window). A run that dropped ends at its drop.
[[nodiscard]] SwapWindow busiestWindow(const std::vector<SwapEvent>& events, double window_s,
                                       double run_end_s);

}  // namespace skillsynth::host::physics
