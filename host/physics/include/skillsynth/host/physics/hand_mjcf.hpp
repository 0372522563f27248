#pragma once
// The MJCF model of the physics bench, generated from one robot description:
// the palm and the four fingers from `kinematics:` (link lengths, finger
// bases), the thumb as its DH chain, joint ranges and friction from the
// actuators, armature, contacts and the balls from `physics:`. Each finger's
// distal joint follows its middle joint through an equality constraint
// (`couplings:`); the thumb is in the model but does not touch the balls (the
// study's thumb was not available for the swap).
//
// Frames: the hand frame of kinematics_config.hpp (x towards the fingertips,
// y towards the thumb, z out of the back of the hand); the static body `hand`
// turns it palm up and tilts the fingertips down by physics.hand_tilt_rad;
// the site `palm_centre` carries the palm frame of the swap detector and the
// trace (x across the fingers, index side positive; y towards the fingertips;
// z out of the palm; origin on the palm surface at physics.palm.centre_m).
// Non-RT.

#include <string>

#include "skillsynth/hal/robot_config.hpp"
#include "skillsynth/host/kinematics/kinematics_config.hpp"
#include "skillsynth/host/physics/physics_config.hpp"

namespace skillsynth::host::physics {

/// The MJCF text. Both balls are of kind `ball_kind` (physics.ball_pair when
/// empty). Throws std::invalid_argument when the description lacks a joint
/// the hand needs (names it) or is not a gifu_hand.
[[nodiscard]] std::string generateHandMjcf(const hal::RobotConfig& robot,
                                           const kinematics::RobotKinematics& kinematics,
                                           const PhysicsConfig& physics,
                                           const std::string& ball_kind = {});

}  // namespace skillsynth::host::physics
