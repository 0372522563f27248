#include "skillsynth/host/dds/teleop_status.hpp"

#include <array>
#include <cstring>
#include <string>

#include "skillsynth/host/dds/controller_client.hpp"

namespace skillsynth::host::dds {
namespace {

nlohmann::json latency(const skillsynth_proto_LatencySummary& l) {
  return {{"p50_us", l.p50_us}, {"p99_us", l.p99_us}, {"max_us", l.max_us}};
}

}  // namespace

const char* teleopPhaseName(std::uint8_t phase) {
  // Index = TELEOP_* of TeleopStatus.idl.
  static constexpr std::array<const char*, 4> kNames = {"waiting", "streaming", "done", "failed"};
  return phase < kNames.size() ? kNames[phase] : "unknown";
}

nlohmann::json teleopStatusToJson(const TeleopStatus& s) {
  return {{"robot", robotIdOf(s.robot_id)},
          {"phase", teleopPhaseName(s.phase)},
          {"fingers", s.fingers},
          {"frames", s.frames},
          {"bad_packets", s.bad_packets},
          {"lost_frames", s.lost_frames},
          {"late_frames", s.late_frames},
          {"timeouts", s.timeouts},
          {"base_occluded", s.base_occluded},
          {"tip_occluded", s.tip_occluded},
          {"jumps", s.jumps},
          {"relocks", s.relocks},
          {"unreachable", s.unreachable},
          {"joint_limited", s.joint_limited},
          {"velocity_limited", s.velocity_limited},
          {"extrapolated", s.extrapolated},
          {"held", s.held},
          {"non_finite", s.non_finite},
          {"setpoints_sent", s.setpoints_sent},
          {"frame_rate_hz", s.frame_rate_hz},
          {"received_to_applied", latency(s.received_to_applied)},
          {"ik_per_frame", latency(s.ik_per_frame)},
          {"failure", std::string(s.failure, ::strnlen(s.failure, sizeof(s.failure)))}};
}

}  // namespace skillsynth::host::dds
