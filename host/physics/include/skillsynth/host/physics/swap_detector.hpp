#pragma once
// Counts ball swaps and detects drops from the balls' centres in the palm
// frame (bench_run.hpp's trace). Non-RT host code.
//
// A swap is half a turn of the line joining the two balls, seen from above
// the palm (x, y): its angle phi(t), unwrapped, measured from its value at
// the start. The count is the net progress, not the motion: after k swaps
// the line has turned k half-turns in one direction and not come back. So
//  - a ball oscillating across the line (phi swinging back and forth by
//    less than half a turn) counts nothing;
//  - half a turn forwards and then back counts one (the state reached), not
//    two: the count is the largest |phi - phi_0| reached in the direction of
//    travel, in whole half-turns, never re-counted on the way back;
//  - a new half-turn counts only once phi has gone `hysteresis_rad` past it,
//    so jitter around exactly k * pi cannot count it twice;
//  - a line shorter than `min_separation_m` in the palm plane (one ball
//    above the other) gives no angle: phi holds until it is long again, and
//    the jump across the gap is taken the short way;
//  - the direction is the first one to reach a half-turn; half-turns the
//    other way are counted apart (`reverse_swaps`) and not in `swaps`, so an
//    optimiser cannot gain by swinging a full turn back and forth.
// A drop is a ball centre outside the hand's workspace (hand_workspace.hpp);
// from the first drop on nothing more is counted.

#include <cstddef>
#include <vector>

#include "skillsynth/host/physics/bench_run.hpp"
#include "skillsynth/host/physics/hand_workspace.hpp"

namespace skillsynth::host::physics {

struct SwapDetectorOptions {
  double hysteresis_rad = 0.35;     ///< ~20 deg past the half-turn
  double min_separation_m = 0.005;  ///< of the line in the palm plane
  HandWorkspace workspace;
};

struct SwapEvent {
  double t_s = 0.0;
  int index = 0;  ///< 1, 2, ...
};

struct SwapCount {
  int swaps = 0;          ///< consistent half-turns in the main direction
  int reverse_swaps = 0;  ///< half-turns reached the other way (not swaps)
  int direction = 0;      ///< +1 counter-clockwise seen from above the palm, -1, 0 none yet
  std::vector<SwapEvent> events;
  bool dropped = false;
  double drop_t_s = 0.0;
  int dropped_ball = -1;                ///< 0 (a) or 1 (b)
  hal::mujoco::Vec3 drop_position_m{};  ///< the dropped ball's centre, palm frame
  double net_turn_rad = 0.0;            ///< phi at the end (or at the drop) - phi_0
  /// Swaps per minute over [t_from, t_to] of the trace (to the drop if any).
  double swaps_per_minute = 0.0;
  /// Mean time between consecutive swaps, s (0 with fewer than two).
  double mean_period_s = 0.0;
};

/// Which face of the workspace a ball centre `p` outside it left by:
/// "index" (+x), "little" (-x), "fingertips" (+y), "wrist" (-y), "below"
/// (-z), "above" (+z), "inside" when it has not left.
[[nodiscard]] const char* dropSide(const hal::mujoco::Vec3& p, const HandWorkspace& workspace = {});

/// Counts over the samples with t_s >= t_from_s (the settling before the tape
/// starts is left out). The samples must be in time order.
[[nodiscard]] SwapCount countSwaps(const std::vector<BallSample>& trace, double t_from_s = 0.0,
                                   const SwapDetectorOptions& options = {});

}  // namespace skillsynth::host::physics
