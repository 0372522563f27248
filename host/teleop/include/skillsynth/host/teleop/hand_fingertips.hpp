#pragma once
// One mocap frame's fingertips in the hand frame: the hand frame from the
// three base markers (calib/hand_frame.hpp), each fingertip marker expressed
// in it. Teleoperation maps them through M and IK; the calibration session
// averages them into H. An absent or NaN marker is occluded. Non-RT host code.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "skillsynth/host/teleop/marker_packet.hpp"

namespace skillsynth::host::teleop {

/// Marker `id`'s position (mm), nullopt when absent or not finite.
[[nodiscard]] std::optional<Eigen::Vector3d> findMarker(const MarkerPacket& packet,
                                                        std::uint32_t id);

struct HandFingertips {
  /// Whether the hand frame was found (the base markers seen, not collinear).
  bool hand_frame = false;
  /// Per requested tip, its position in the hand frame (mm); nullopt when the
  /// tip or the hand frame is missing.
  std::vector<std::optional<Eigen::Vector3d>> tips_mm;
};

/// `base_ids`: origin, on the x axis, in the x-y plane; all 0: the markers are
/// in the hand frame already (`--base none`).
[[nodiscard]] HandFingertips fingertipsInHandFrame(const MarkerPacket& packet,
                                                   const std::array<std::uint32_t, 3>& base_ids,
                                                   const std::vector<std::uint32_t>& tip_ids);

}  // namespace skillsynth::host::teleop
