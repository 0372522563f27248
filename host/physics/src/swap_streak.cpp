#include "skillsynth/host/physics/swap_streak.hpp"

#include <algorithm>

namespace skillsynth::host::physics {
namespace {

// Swap times come from trace samples (multiples of 10 ms in floating point):
// window edges are taken this much early, so a swap exactly one window after
// another is out of a window that starts at the first whichever way the
// rounding went.
constexpr double kEdgeS = 1e-6;

}  // namespace

SwapStreak longestStreak(const std::vector<SwapEvent>& events, double max_gap_s) {
  SwapStreak best;
  SwapStreak current;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const double t = events[i].t_s;
    if (i > 0 && t - events[i - 1].t_s <= max_gap_s + kEdgeS) {
      ++current.swaps;
      current.end_s = t;
    } else {
      current = SwapStreak{1, t, t};
    }
    if (current.swaps > best.swaps) {
      best = current;
    }
  }
  return best;
}

int swapsBetween(const std::vector<SwapEvent>& events, double from_s, double to_s) {
  return static_cast<int>(std::count_if(events.begin(), events.end(), [&](const SwapEvent& e) {
    return e.t_s >= from_s - kEdgeS && e.t_s < to_s - kEdgeS;
  }));
}

SwapWindow busiestWindow(const std::vector<SwapEvent>& events, double window_s, double run_end_s) {
  SwapWindow best;
  const double end = std::max(0.0, run_end_s);
  if (window_s >= end) {
    // The run is shorter than the window: the whole run is the one window
    // (its last sample included).
    best.window_s = end;
    best.swaps = static_cast<int>(std::count_if(
        events.begin(), events.end(), [&](const SwapEvent& e) { return e.t_s <= end + kEdgeS; }));
    return best;
  }
  best.window_s = window_s;
  const double last_start = end - window_s;
  // A window holding the most can always be slid forwards until it starts at
  // a swap (or at the last start the run allows): those are the candidates.
  std::vector<double> starts{0.0, last_start};
  for (const SwapEvent& e : events) {
    if (e.t_s <= last_start) {
      starts.push_back(e.t_s);
    }
  }
  std::sort(starts.begin(), starts.end());
  best.swaps = -1;
  for (const double s : starts) {
    const int n = swapsBetween(events, s, s + window_s);
    if (n > best.swaps) {
      best.swaps = n;
      best.start_s = s;
    }
  }
  return best;
}

}  // namespace skillsynth::host::physics
