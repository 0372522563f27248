#pragma once
// The hand's pose over a span of a Qualisys recording, from its three hand
// markers: the demonstration the learning pipeline segments and maps. Non-RT.

#include "skillsynth/host/learn/embodiment_map.hpp"
#include "skillsynth/host/mocap_tsv.hpp"

namespace skillsynth::host::learn {

/// The hand's pose trajectory over frames [first_frame, last_frame]: position
/// the centroid of the markers `Hand top`, `Hand left`, `Hand right`;
/// orientation x from left to right, z normal to the plane of the three
/// markers (towards the back of the hand: x cross (top - mid(left, right))),
/// y = z cross x. Times start at 0. A missing hand sample throws InputError.
[[nodiscard]] PoseTrajectory handPoseTrajectory(const MocapRecording& recording, int first_frame,
                                                int last_frame);

}  // namespace skillsynth::host::learn
