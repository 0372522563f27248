#include "skillsynth/host/dds/status_text.hpp"

#include <array>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "skillsynth/host/dds/controller_client.hpp"

namespace skillsynth::host::dds {

namespace {

std::string text(const char* s) {
  return {s, ::strnlen(s, sizeof(skillsynth_proto_TextCode))};
}

nlohmann::json latency(const skillsynth_proto_LatencySummary& l) {
  return {{"p50_us", l.p50_us}, {"p99_us", l.p99_us}, {"max_us", l.max_us}};
}

const char* topicName(std::uint8_t topic);

}  // namespace

const char* stateName(std::uint8_t state) {
  // Index = proto SAFETY_STATE_* (rt::SafetyState).
  static constexpr std::array<const char*, 7> kNames = {"INIT",  "DISABLED", "ENABLED", "HOLD",
                                                        "FAULT", "ESTOP",    "HOMING"};
  return state < kNames.size() ? kNames[state] : "UNKNOWN";
}

const char* homingPhaseName(std::uint8_t phase) {
  // Index = ControllerStatus.homing_phase (rt::HomingPhase).
  static constexpr std::array<const char*, 7> kNames = {"idle",    "waiting", "clearance", "search",
                                                        "backoff", "done",    "failed"};
  return phase < kNames.size() ? kNames[phase] : "unknown";
}

bool jointReferenced(const Status& status, std::uint32_t joint) noexcept {
  return joint < 32 && ((status.referenced_mask >> joint) & 1U) != 0;
}

bool allReferenced(const Status& status) noexcept {
  const std::uint32_t n = status.joint_count;
  const std::uint32_t all = n >= 32 ? ~std::uint32_t{0} : (std::uint32_t{1} << n) - 1U;
  return (status.referenced_mask & all) == all;
}

namespace {

const char* topicName(std::uint8_t topic) {
  return topic == skillsynth_proto_WRITER_TOPIC_COMMAND ? "command" : "setpoint";
}

}  // namespace

std::string guidText(const std::uint8_t (&guid)[16]) {
  bool any = false;
  std::string out;
  char buf[3];
  for (const std::uint8_t b : guid) {
    any = any || b != 0;
    std::snprintf(buf, sizeof buf, "%02x", b);
    out += buf;
  }
  return any ? out : std::string();
}

nlohmann::json commandResultToJson(const skillsynth_proto_CommandResult& r) {
  return {{"sequence", r.sequence_number},
          {"command", std::string(commandName(r.kind))},
          {"result", r.result == skillsynth_proto_COMMAND_ACCEPTED ? "accepted" : "refused"},
          {"reason", text(r.reason)},
          {"state", stateName(r.safety_state)}};
}

std::vector<std::string> jointNamesOf(const Status& status) {
  std::vector<std::string> names;
  const std::uint32_t n = status.joint_count < skillsynth_proto_MAX_JOINTS
                              ? status.joint_count
                              : skillsynth_proto_MAX_JOINTS;
  for (std::uint32_t i = 0; i < n; ++i) {
    names.push_back(text(status.joint_names[i]));
  }
  return names;
}

namespace {

/// The state, the loop's and the stream's counters, timings and owner, and
/// whether DDS Security guards the domain: the lines every status has.
void appendCounters(std::ostringstream& o, const Status& s) {
  o << "robot " << robotIdOf(s.robot_id) << ": " << text(s.safety_state_text);
  if (s.fault_code != 0) {
    o << "  fault " << text(s.fault_text) << " (joint " << s.fault_joint << ")";
  }
  o << "\n  cycles " << s.cycles << "  period " << static_cast<double>(s.period_ns) * 1e-6
    << " ms  overruns " << s.overruns << "  joints " << s.joint_count << "\n";
  o << "  setpoints received " << s.setpoints_received << "  applied " << s.setpoints_applied
    << "  superseded " << s.setpoints_superseded << "  rejected " << s.setpoints_rejected
    << " (non-finite " << s.rejected_non_finite << ", joint count " << s.rejected_joint_count
    << ", limit " << s.rejected_limit << ", sequence " << s.rejected_sequence << ", other "
    << s.rejected_other << ", not owner " << s.rejected_not_owner << ", rate limited "
    << s.rejected_rate_limited << ")";
  if (s.last_rejection[0] != '\0') {
    o << " last " << text(s.last_rejection);
  }
  o << "\n  setpoint age ";
  if (s.setpoint_age_ns < 0) {
    o << "- (no stream)";
  } else {
    o << static_cast<double>(s.setpoint_age_ns) * 1e-6 << " ms";
  }
  o << "  deadline misses " << s.setpoint_deadline_missed << "\n";
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "  wake-up p50/p99/max %.1f/%.1f/%.1f us  compute %.1f/%.1f/%.1f us\n",
                s.wakeup.p50_us, s.wakeup.p99_us, s.wakeup.max_us, s.compute.p50_us,
                s.compute.p99_us, s.compute.max_us);
  o << buf;
  o << "  last command " << s.last_command_sequence << "  commands rejected " << s.commands_rejected
    << " (rate limited " << s.commands_rate_limited << ")  state samples dropped "
    << s.state_samples_dropped << "\n";
  const std::string owner = guidText(s.stream_owner);
  o << "  stream owner " << (owner.empty() ? "- (open to the next stream)" : owner) << "  changes "
    << s.stream_owner_changes << "\n";
  o << "  dds security "
    << (s.secure ? "on (authenticated, access-controlled)" : "off (any host on the domain)")
    << "\n";
}

/// A line per recent command result, and per writer the controller counted
/// anything of (an empty, silent table row is left out).
void appendCommandsAndWriters(std::ostringstream& o, const Status& s) {
  for (const auto& r : s.command_results) {
    if (r.sequence_number == 0) {
      continue;
    }
    o << "  command " << r.sequence_number << " " << commandName(r.kind) << ": "
      << (r.result == skillsynth_proto_COMMAND_ACCEPTED ? "accepted" : "refused") << " in "
      << stateName(r.safety_state);
    if (r.reason[0] != '\0') {
      o << " (" << text(r.reason) << ")";
    }
    o << "\n";
  }
  for (const auto& w : s.writers) {
    const std::string id = guidText(w.guid);
    if (id.empty() && w.accepted == 0 && w.rejected_not_owner == 0 &&
        w.rejected_rate_limited == 0 && w.rejected_invalid == 0) {
      continue;
    }
    o << "  writer " << (id.empty() ? "?" : id) << " " << topicName(w.topic)
      << (w.owner ? " (owner)" : "") << ": accepted " << w.accepted << ", not owner "
      << w.rejected_not_owner << ", rate limited " << w.rejected_rate_limited << ", invalid "
      << w.rejected_invalid << ", sequence " << w.rejected_sequence << ", commands refused "
      << w.commands_refused << "\n";
  }
  if (s.untracked_writer_rejections != 0) {
    o << "  rejections of writers past the table " << s.untracked_writer_rejections << "\n";
  }
}

/// How many joints are referenced, which are not (they need `home` before
/// enable), and each homing joint's phase and offset.
void appendReferencing(std::ostringstream& o, const Status& s) {
  const std::vector<std::string> names = jointNamesOf(s);
  std::size_t referenced = 0;
  std::string unreferenced;
  for (std::uint32_t i = 0; i < names.size(); ++i) {
    if (jointReferenced(s, i)) {
      ++referenced;
    } else {
      unreferenced += (unreferenced.empty() ? "" : ", ") + names[i];
    }
  }
  o << "  referenced " << referenced << "/" << names.size() << " joints";
  if (!unreferenced.empty()) {
    o << " (not: " << unreferenced << "; `skillsynth home` before enable)";
  }
  o << "\n";
  char buf[200];
  for (std::uint32_t i = 0; i < names.size(); ++i) {
    if (s.homing_phase[i] != 0) {
      std::snprintf(buf, sizeof buf, "  homing %-14s %-9s offset %+.5f rad\n", names[i].c_str(),
                    homingPhaseName(s.homing_phase[i]), s.reference_offset_rad[i]);
      o << buf;
    }
  }
}

}  // namespace

std::string statusToText(const Status& s) {
  std::ostringstream o;
  appendCounters(o, s);
  appendCommandsAndWriters(o, s);
  appendReferencing(o, s);
  return o.str();
}

nlohmann::json statusToJson(const Status& s) {
  nlohmann::json j;
  j["robot"] = robotIdOf(s.robot_id);
  j["publication"] = s.publication;
  j["stamp_ns"] = s.stamp_ns;
  j["period_s"] = static_cast<double>(s.period_ns) * 1e-9;
  j["cycles"] = s.cycles;
  j["state"] = text(s.safety_state_text);
  j["state_code"] = s.safety_state;
  j["fault"] = text(s.fault_text);
  j["fault_code"] = s.fault_code;
  j["fault_joint"] = s.fault_joint;
  j["overruns"] = s.overruns;
  j["setpoint_age_s"] = s.setpoint_age_ns < 0
                            ? nlohmann::json(nullptr)
                            : nlohmann::json(static_cast<double>(s.setpoint_age_ns) * 1e-9);
  j["setpoints_received"] = s.setpoints_received;
  j["setpoints_applied"] = s.setpoints_applied;
  j["setpoints_rejected"] = s.setpoints_rejected;
  j["rejected"] = {{"non_finite", s.rejected_non_finite},
                   {"joint_count", s.rejected_joint_count},
                   {"limit", s.rejected_limit},
                   {"sequence", s.rejected_sequence},
                   {"other", s.rejected_other},
                   {"not_owner", s.rejected_not_owner},
                   {"rate_limited", s.rejected_rate_limited}};
  j["setpoints_accepted"] = s.setpoints_accepted;
  j["setpoints_superseded"] = s.setpoints_superseded;
  j["last_rejection"] = text(s.last_rejection);
  j["setpoint_deadline_missed"] = s.setpoint_deadline_missed;
  j["last_command_sequence"] = s.last_command_sequence;
  j["commands_rejected"] = s.commands_rejected;
  j["commands_rate_limited"] = s.commands_rate_limited;
  j["stream_owner"] = guidText(s.stream_owner);
  j["stream_owner_changes"] = s.stream_owner_changes;
  j["secure"] = s.secure;
  j["command_results"] = nlohmann::json::array();
  for (const auto& r : s.command_results) {
    if (r.sequence_number != 0) {
      j["command_results"].push_back(commandResultToJson(r));
    }
  }
  j["writers"] = nlohmann::json::array();
  for (const auto& w : s.writers) {
    const std::string id = guidText(w.guid);
    if (id.empty() && w.accepted == 0 && w.rejected_not_owner == 0 &&
        w.rejected_rate_limited == 0 && w.rejected_invalid == 0) {
      continue;
    }
    j["writers"].push_back({{"guid", id},
                            {"topic", topicName(w.topic)},
                            {"owner", w.owner},
                            {"accepted", w.accepted},
                            {"rejected",
                             {{"not_owner", w.rejected_not_owner},
                              {"rate_limited", w.rejected_rate_limited},
                              {"invalid", w.rejected_invalid},
                              {"sequence", w.rejected_sequence}}},
                            {"commands_refused", w.commands_refused}});
  }
  j["untracked_writer_rejections"] = s.untracked_writer_rejections;
  j["state_samples_dropped"] = s.state_samples_dropped;
  j["wakeup"] = latency(s.wakeup);
  j["compute"] = latency(s.compute);
  j["joints"] = jointNamesOf(s);
  j["all_referenced"] = allReferenced(s);
  j["referencing"] = nlohmann::json::array();
  const std::vector<std::string> names = jointNamesOf(s);
  for (std::uint32_t i = 0; i < names.size(); ++i) {
    j["referencing"].push_back({{"joint", names[i]},
                                {"referenced", jointReferenced(s, i)},
                                {"homing_phase", homingPhaseName(s.homing_phase[i])},
                                {"offset_rad", s.reference_offset_rad[i]}});
  }
  return j;
}

}  // namespace skillsynth::host::dds
