#include "skillsynth/host/physics/ball_placement.hpp"

#include <stdexcept>

namespace skillsynth::host::physics {
namespace {

// The nearest geom looked for around a ball, m: anything farther is clear.
constexpr double kProbeM = 0.005;
constexpr double kRaiseStepM = 0.001;

}  // namespace

const char* toString(StartProtocol p) noexcept {
  return p == StartProtocol::kPlaced ? "placed" : "rest";
}

StartProtocol parseStartProtocol(const std::string& word) {
  if (word == "rest") {
    return StartProtocol::kRest;
  }
  if (word == "placed") {
    return StartProtocol::kPlaced;
  }
  throw std::invalid_argument("start protocol '" + word + "': rest or placed");
}

BallPlacement placeBallsClear(hal::mujoco::MujocoScene& scene,
                              const std::array<hal::mujoco::Vec3, 2>& starts_m) {
  BallPlacement out;
  // Both balls out of the way first (far above the hand), so the first one
  // placed is not kept off by where the other happened to be.
  scene.placeBall(0, hal::mujoco::Vec3{0.0, 0.0, 1.0});
  scene.placeBall(1, hal::mujoco::Vec3{0.0, 0.0, 2.0});
  for (int k = 0; k < 2; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    const hal::mujoco::Vec3& s = starts_m[ks];
    const double radius = scene.ballRadiusM(k);
    for (double raise = 0.0;; raise += kRaiseStepM) {
      if (raise > kMaxPlacementRaiseM + 1e-9) {
        throw NoPlacement("ball " + std::to_string(k) + " finds no place at (" +
                          std::to_string(s[0]) + ", " + std::to_string(s[1]) +
                          ") m clear of the hand within " + std::to_string(kMaxPlacementRaiseM) +
                          " m above the palm");
      }
      const hal::mujoco::Vec3 centre{s[0], s[1], s[2] + radius + raise};
      scene.placeBall(k, centre);
      const double clearance = scene.ballClearanceM(k, kProbeM);
      if (clearance >= kPlacedClearanceM - 1e-6) {
        out.centre_palm_m[ks] = centre;
        out.raised_m[ks] = raise;
        out.clearance_m[ks] = clearance;
        break;
      }
    }
  }
  return out;
}

}  // namespace skillsynth::host::physics
