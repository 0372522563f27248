#pragma once
// Step 1 of `prepare` (issue 5, in time since issue 9): the operator rests at
// the end of a recording; that idle tail carries no skill and would only slow
// the loop down.
//
// Non-RT only.

#include <Eigen/Core>

namespace skillsynth::host::traj {

/// Number of leading samples kept after dropping the trailing idle part: the
/// longest suffix in which no joint changes by more than `threshold_rad` per
/// cycle of `cycle_rate_hz` (see tape_cycle.hpp) is dropped, except its first
/// sample. `values_rad` is samples x joints at `rate_hz`. Returns rows() when
/// the last change is above the threshold, 1 when no change is, 0 for no
/// samples. At rate_hz == cycle_rate_hz the change per cycle is the change
/// between neighbouring samples.
[[nodiscard]] Eigen::Index idleCropLength(const Eigen::MatrixXd& values_rad, double threshold_rad,
                                          double rate_hz, double cycle_rate_hz);

}  // namespace skillsynth::host::traj
