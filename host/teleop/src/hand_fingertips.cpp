#include "skillsynth/host/teleop/hand_fingertips.hpp"

#include <stdexcept>

#include "skillsynth/host/calib/hand_frame.hpp"

namespace skillsynth::host::teleop {

std::optional<Eigen::Vector3d> findMarker(const MarkerPacket& packet, std::uint32_t id) {
  for (const MarkerSample& m : packet.markers) {
    if (m.id == id) {
      const Eigen::Vector3d p(m.x_mm, m.y_mm, m.z_mm);
      return p.allFinite() ? std::optional<Eigen::Vector3d>(p) : std::nullopt;
    }
  }
  return std::nullopt;
}

HandFingertips fingertipsInHandFrame(const MarkerPacket& packet,
                                     const std::array<std::uint32_t, 3>& base_ids,
                                     const std::vector<std::uint32_t>& tip_ids) {
  std::optional<Eigen::Isometry3d> T_world_hand;
  if (base_ids[0] == 0) {
    T_world_hand = Eigen::Isometry3d::Identity();  // already in the hand frame
  } else {
    const auto o = findMarker(packet, base_ids[0]);
    const auto x = findMarker(packet, base_ids[1]);
    const auto xy = findMarker(packet, base_ids[2]);
    if (o && x && xy) {
      try {
        T_world_hand = calib::handFrameFromMarkers(*o, *x, *xy);
      } catch (const std::invalid_argument&) {
        // Collinear or repeated base markers: no frame this time.
      }
    }
  }
  HandFingertips out;
  out.hand_frame = T_world_hand.has_value();
  out.tips_mm.resize(tip_ids.size());
  for (std::size_t i = 0; i < tip_ids.size() && T_world_hand; ++i) {
    if (const auto tip = findMarker(packet, tip_ids[i])) {
      out.tips_mm[i] = calib::toHandFrame(*T_world_hand, *tip);
    }
  }
  return out;
}

}  // namespace skillsynth::host::teleop
