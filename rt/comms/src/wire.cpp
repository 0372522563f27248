#include "wire.hpp"

#include <cstring>

namespace skillsynth::rt::wire {

bool addressesRobot(const char* wire_id, std::string_view robot) noexcept {
  if (wire_id[0] == '\0') {
    return true;
  }
  const std::size_t n = ::strnlen(wire_id, sizeof(skillsynth_proto_RobotId));
  return std::string_view(wire_id, n) == robot;
}

void fromWire(const skillsynth_proto_JointSetpoint& in, Setpoint& out) noexcept {
  out.sequence = in.sequence_number;
  out.stamp_ns = in.stamp_ns;
  out.mode = static_cast<SetpointMode>(in.mode);
  out.joint_count = in.joint_count;
  std::memcpy(out.position_rad.data(), in.position_rad, sizeof(in.position_rad));
  std::memcpy(out.velocity_rad_s.data(), in.velocity_rad_s, sizeof(in.velocity_rad_s));
  std::memcpy(out.feedforward_a.data(), in.feedforward_a, sizeof(in.feedforward_a));
}

bool fromWire(const skillsynth_proto_ControllerCommand& in, Command& out) noexcept {
  if (in.kind > skillsynth_proto_COMMAND_HOME) {
    return false;
  }
  out.kind = static_cast<CommandKind>(in.kind);
  out.sequence = in.sequence_number;
  out.joint_mask = in.kind == skillsynth_proto_COMMAND_HOME ? in.joint_mask : 0;
  return true;
}

void toWire(const StateSample& in, std::string_view robot, std::int64_t received_ns,
            skillsynth_proto_JointState& out) noexcept {
  copyText(out.robot_id, robot);
  out.cycle = in.cycle;
  out.stamp_ns = in.stamp_ns;
  out.safety_state = static_cast<std::uint8_t>(in.state);
  out.joint_count = in.joint_count;
  std::memcpy(out.position_rad, in.position_rad.data(), sizeof(out.position_rad));
  std::memcpy(out.velocity_rad_s, in.velocity_rad_s.data(), sizeof(out.velocity_rad_s));
  std::memcpy(out.current_a, in.current_a.data(), sizeof(out.current_a));
  std::memcpy(out.command_a, in.command_a.data(), sizeof(out.command_a));
  std::memcpy(out.reference_rad, in.reference_rad.data(), sizeof(out.reference_rad));
  std::memcpy(out.setpoint_rad, in.setpoint_rad.data(), sizeof(out.setpoint_rad));
  out.setpoint_sequence = in.setpoint_sequence;
  out.setpoint_stamp_ns = in.setpoint_stamp_ns;
  out.setpoint_received_ns = received_ns;
  out.setpoint_applied_ns = in.setpoint_applied_ns;
}

}  // namespace skillsynth::rt::wire
