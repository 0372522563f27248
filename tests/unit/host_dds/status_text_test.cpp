// `skillsynth status`'s text (host/dds/status_text.hpp): every section of a
// status as people read it, pinned line by line.

#include "skillsynth/host/dds/status_text.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

namespace skillsynth::host::dds {
namespace {

void setText(skillsynth_proto_TextCode& field, const char* text) {
  std::strncpy(field, text, sizeof field - 1);
}

/// A hand in HOLD after a fault on joint 1, with a rejection, a refused
/// command, an owner and two writers, one joint unreferenced and homing.
Status holdingHand() {
  Status s{};
  setText(s.robot_id, "gifu_hand");
  s.safety_state = skillsynth_proto_SAFETY_STATE_HOLD;
  setText(s.safety_state_text, "HOLD");
  s.fault_code = 3;
  setText(s.fault_text, "following_error");
  s.fault_joint = 1;
  s.cycles = 12000;
  s.period_ns = 2'000'000;
  s.overruns = 2;
  s.joint_count = 2;
  setText(s.joint_names[0], "thumb_j1");
  setText(s.joint_names[1], "thumb_j2");
  s.setpoints_received = 500;
  s.setpoints_applied = 490;
  s.setpoints_superseded = 7;
  s.setpoints_rejected = 3;
  s.rejected_limit = 2;
  s.rejected_not_owner = 1;
  setText(s.last_rejection, "limit");
  s.setpoint_age_ns = 1'500'000;
  s.setpoint_deadline_missed = 4;
  s.wakeup = {12.5, 40.25, 80.0};
  s.compute = {3.0, 5.5, 9.75};
  s.last_command_sequence = 9;
  s.commands_rejected = 1;
  s.state_samples_dropped = 5;
  s.stream_owner[15] = 0xab;
  s.stream_owner_changes = 2;
  s.command_results[0].sequence_number = 9;
  s.command_results[0].kind = skillsynth_proto_COMMAND_ENABLE;
  s.command_results[0].result = skillsynth_proto_COMMAND_REFUSED;
  s.command_results[0].safety_state = skillsynth_proto_SAFETY_STATE_HOLD;
  setText(s.command_results[0].reason, "not_referenced");
  s.writers[0].guid[0] = 0x01;
  s.writers[0].topic = skillsynth_proto_WRITER_TOPIC_SETPOINT;
  s.writers[0].owner = true;
  s.writers[0].accepted = 497;
  s.writers[1].topic = skillsynth_proto_WRITER_TOPIC_COMMAND;
  s.writers[1].commands_refused = 1;
  s.writers[1].rejected_invalid = 1;
  s.untracked_writer_rejections = 6;
  s.referenced_mask = 0x1;
  s.homing_phase[1] = 3;
  s.reference_offset_rad[1] = -0.125;
  return s;
}

TEST(StatusText, EverySectionOfAStatus) {
  EXPECT_EQ(statusToText(holdingHand()),
            "robot gifu_hand: HOLD  fault following_error (joint 1)\n"
            "  cycles 12000  period 2 ms  overruns 2  joints 2\n"
            "  setpoints received 500  applied 490  superseded 7  rejected 3 (non-finite 0, joint "
            "count 0, limit 2, sequence 0, other 0, not owner 1, rate limited 0) last limit\n"
            "  setpoint age 1.5 ms  deadline misses 4\n"
            "  wake-up p50/p99/max 12.5/40.2/80.0 us  compute 3.0/5.5/9.8 us\n"
            "  last command 9  commands rejected 1 (rate limited 0)  state samples dropped 5\n"
            "  stream owner 000000000000000000000000000000ab  changes 2\n"
            "  dds security off (any host on the domain)\n"
            "  command 9 enable: refused in HOLD (not_referenced)\n"
            "  writer 01000000000000000000000000000000 setpoint (owner): accepted 497, not owner "
            "0, rate limited 0, invalid 0, sequence 0, commands refused 0\n"
            "  writer ? command: accepted 0, not owner 0, rate limited 0, invalid 1, sequence 0, "
            "commands refused 1\n"
            "  rejections of writers past the table 6\n"
            "  referenced 1/2 joints (not: thumb_j2; `skillsynth home` before enable)\n"
            "  homing thumb_j2       search    offset -0.12500 rad\n");
}

TEST(StatusText, AQuietStatusSaysSo) {
  Status s{};
  setText(s.robot_id, "ur5");
  setText(s.safety_state_text, "DISABLED");
  s.setpoint_age_ns = -1;
  s.secure = true;
  s.joint_count = 1;
  setText(s.joint_names[0], "shoulder_pan");
  s.referenced_mask = 0x1;
  // No fault, stream, command, writer or homing: those lines are left out.
  EXPECT_EQ(statusToText(s),
            "robot ur5: DISABLED\n"
            "  cycles 0  period 0 ms  overruns 0  joints 1\n"
            "  setpoints received 0  applied 0  superseded 0  rejected 0 (non-finite 0, joint "
            "count 0, limit 0, sequence 0, other 0, not owner 0, rate limited 0)\n"
            "  setpoint age - (no stream)  deadline misses 0\n"
            "  wake-up p50/p99/max 0.0/0.0/0.0 us  compute 0.0/0.0/0.0 us\n"
            "  last command 0  commands rejected 0 (rate limited 0)  state samples dropped 0\n"
            "  stream owner - (open to the next stream)  changes 0\n"
            "  dds security on (authenticated, access-controlled)\n"
            "  referenced 1/1 joints\n");
}

}  // namespace
}  // namespace skillsynth::host::dds
