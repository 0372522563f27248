#pragma once
// Joint-space containers with a compile-time capacity, so the RT side never
// allocates: a robot uses the first N entries of each array.

#include <array>
#include <cstddef>
#include <cstdint>

namespace skillsynth::hal {

/// Compile-time maximum number of joints or actuators of one robot. The Gifu
/// Hand has 16 actuators and 20 kinematic joints; a UR arm has 6.
inline constexpr std::size_t kMaxJoints = 32;

/// One value per joint (or actuator); only the first `count` entries are used.
template <typename T>
using PerJoint = std::array<T, kMaxJoints>;

/// Joint-space vector in SI units (rad, rad/s, A, ...), as the name of the
/// variable holding it says.
using JointVector = PerJoint<double>;

}  // namespace skillsynth::hal
