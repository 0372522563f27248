#pragma once
// What one actuator is asked to track in one cycle.

namespace skillsynth::rt {

/// Reference of one actuator (joint side): position, velocity and the
/// feed-forward current added to the PD output.
struct JointReference {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  double feedforward_a = 0.0;
};

}  // namespace skillsynth::rt
