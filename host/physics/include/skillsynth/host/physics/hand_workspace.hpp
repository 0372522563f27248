#pragma once
// The hand's workspace in the palm frame (x across the fingers, y towards the
// fingertips, z out of the palm, origin at the palm centre; metres): a ball
// whose centre leaves it has dropped. NOMINAL bounds for the generated Gifu
// Hand: the palm's width plus a finger's thickness either side, from the
// wrist end of the palm to beyond the stretched fingertips, from below the
// palm surface to a ball's height above the curled fingers.

#include <cmath>

#include "skillsynth/hal/mujoco/mujoco_scene.hpp"

namespace skillsynth::host::physics {

struct HandWorkspace {
  double half_width_m = 0.065;
  double y_min_m = -0.065;
  double y_max_m = 0.15;
  double z_min_m = -0.02;
  double z_max_m = 0.12;

  [[nodiscard]] bool contains(const hal::mujoco::Vec3& p) const noexcept {
    return std::abs(p[0]) <= half_width_m && p[1] >= y_min_m && p[1] <= y_max_m &&
           p[2] >= z_min_m && p[2] <= z_max_m;
  }
};

}  // namespace skillsynth::host::physics
