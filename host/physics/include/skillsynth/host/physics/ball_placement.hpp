#pragma once
// How a run starts (issue 16, target A): the study's operator put the balls
// into the hand as it stood in its starting posture, and then the tape
// played. Two protocols, so the figures of both stay comparable:
//  - rest: the hand starts in the rest posture (fingers curled away from the
//    palm's centre), the balls on the palm; for the first half of the
//    settling the hand holds rest, then blends to the tape's first sample
//    while the balls are in it (until session 8, the only one);
//  - placed: the hand starts in the tape's first posture and holds it; the
//    balls are set down in it, each at its start across the palm raised until
//    it is clear of every finger and of the other ball, and held by heavy
//    viscous damping (a hand setting them down gently) for the first part of
//    the settling; then the damping is taken away and they lie on their own
//    until the tape starts. Where the posture does not hold a ball there (it
//    rolls off over a flat finger), the operator tries again with the pair
//    moved across the palm, 2 mm at a time either way (bench_run.cpp), and
//    takes the first place where both lie still when the tape starts.
// Non-RT host code.

#include <array>
#include <stdexcept>
#include <string>

#include "skillsynth/hal/mujoco/mujoco_scene.hpp"

namespace skillsynth::host::physics {

enum class StartProtocol { kRest, kPlaced };

/// "rest" or "placed".
[[nodiscard]] const char* toString(StartProtocol p) noexcept;
/// Parses "rest" or "placed"; throws std::invalid_argument naming the word.
[[nodiscard]] StartProtocol parseStartProtocol(const std::string& word);

/// The clearance a placed ball keeps from every geom, m: as the description's
/// starts keep from the palm (their bottom 0.5 mm above it).
inline constexpr double kPlacedClearanceM = 0.0005;
/// How far a ball is raised at most looking for a clear place, m.
inline constexpr double kMaxPlacementRaiseM = 0.08;

/// The steps the pair is moved across the palm (palm x, both balls alike)
/// when the first posture does not hold it at its starts, m, and how far at
/// most either way: the operator's next tries, nearer the fingers that curl.
inline constexpr double kPlacementShiftStepM = 0.002;
inline constexpr double kMaxPlacementShiftM = 0.016;
/// A ball slower than this when the tape starts lies at rest, m/s.
inline constexpr double kRestingSpeedMps = 0.005;

struct BallPlacement {
  std::array<hal::mujoco::Vec3, 2> centre_palm_m{};  ///< where each ball was put
  std::array<double, 2> raised_m{};                  ///< above its start
  std::array<double, 2> clearance_m{};               ///< to the nearest geom there
  double shift_x_m = 0.0;  ///< the pair moved across the palm from its starts
  int tries = 0;           ///< settlings played to find a place that holds
  bool resting = false;    ///< both at rest in the hand at t = 0 on the try taken
};

/// A ball finds no clear place at its start: the posture covers it (a
/// finger over the palm there) all the way up. The operator's next try, the
/// pair moved across the palm, may still find one.
class NoPlacement : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The fault a run reports when no try could set the balls down.
inline constexpr const char* kNoPlacementFault = "no_placement";

/// Puts the balls of `scene` (the hand already in its starting posture) at
/// rest at their starts, `starts_m` in the palm frame with z the height of
/// the ball's bottom over the palm (as MujocoScene::reset), ball 0 first,
/// each raised in 1 mm steps until it is at least kPlacedClearanceM from
/// every geom, the other ball included. Throws NoPlacement when a ball finds
/// no clear place within kMaxPlacementRaiseM.
BallPlacement placeBallsClear(hal::mujoco::MujocoScene& scene,
                              const std::array<hal::mujoco::Vec3, 2>& starts_m);

}  // namespace skillsynth::host::physics
