#pragma once
// Set-up options of the bench plant (hal::mock::MockHardware).

#include <cstdint>

#include "skillsynth/hal/joint_types.hpp"
#include "skillsynth/hal/mock/actuator_plant.hpp"

namespace skillsynth::hal::mock {

struct MockOptions {
  /// Integration sub-steps per robot period (config.period_ns); >= 1.
  unsigned substeps = 10;
  /// Seed of the A/D noise: the same seed and outputs give the same frames.
  std::uint64_t seed = 1;
  /// Initial joint angle per actuator, rad (all zero by default).
  JointVector initial_position_rad{};
  /// Initial joint velocity per actuator, rad/s (all zero by default).
  JointVector initial_velocity_rad_s{};
  /// Where the hard stops sit and how stiff they are.
  HardStopOptions hard_stops{};
  /// SensorFrame::stamp_ns = simulated time + this, ns. Set it to the loop's
  /// CLOCK_MONOTONIC start time to make stamps comparable with wall time.
  std::uint64_t stamp_offset_ns = 0;
  /// The backend's declared safe output per actuator (output units; zero by
  /// default), as a drive whose zero is not its safe value would declare.
  JointVector safe_output{};
  /// The counters read the true angle from the first read and the backend
  /// says so (CyclicIo::referencedAtStart): the loop need not home. Off by
  /// default: like the real hand's incremental counters, the bench plant
  /// must be homed before it may be enabled. For tests that are not about
  /// homing.
  bool referenced_at_start = false;
  /// What each counter reads beyond the true angle, counts: an incremental
  /// counter powers up anywhere (homing tests use random values).
  PerJoint<std::int64_t> encoder_offset_counts{};
};

}  // namespace skillsynth::hal::mock
