#pragma once
// Host side of the skillsynth DDS topics (proto/): one participant with the
// topics, and typed readers and writers using the shared QoS
// (proto/include/skillsynth/proto/topics.h). Non-RT; errors throw
// std::runtime_error naming the DDS call.

#include <cstdint>
#include <string>

#include "skillsynth/base/monotonic_clock.hpp"
#include "skillsynth/proto/entity.hpp"
#include "skillsynth/proto/participant.hpp"

namespace skillsynth::host::dds {

/// CLOCK_MONOTONIC, ns: the clock of every stamp on the wire (base/monotonic_clock.hpp).
using base::monotonicNs;

/// A DDS participant on one domain with the skillsynth topics created.
class Domain {
 public:
  /// `domain_id`: the DDS domain (CYCLONEDDS_URI selects the interfaces).
  /// `security_dir`: a participant folder of toolchain/security/make-pki
  /// (`--security DIR`), or empty for the plain participant; a folder that
  /// fails its check throws proto::SecurityConfigError (exit 2).
  explicit Domain(std::uint32_t domain_id, const std::string& security_dir = {});

  [[nodiscard]] dds_entity_t participant() const noexcept { return participant_.get(); }
  /// The topics. In secure mode a topic the participant's permissions
  /// neither let it publish nor read is not created: its accessor throws
  /// std::runtime_error ("... Not Allowed By Security ..."), so a watch-only
  /// host fails when it tries to write, not when it joins.
  [[nodiscard]] dds_entity_t setpointTopic() const { return topic(setpoint_topic_, "setpoint"); }
  [[nodiscard]] dds_entity_t stateTopic() const { return topic(state_topic_, "state"); }
  [[nodiscard]] dds_entity_t statusTopic() const { return topic(status_topic_, "status"); }
  [[nodiscard]] dds_entity_t commandTopic() const { return topic(command_topic_, "command"); }
  /// Host -> host: `skillsynth teleop`'s counters (TeleopStatus.idl).
  [[nodiscard]] dds_entity_t teleopStatusTopic() const {
    return topic(teleop_status_topic_, "teleop status");
  }
  [[nodiscard]] std::uint32_t domainId() const noexcept { return domain_id_; }
  /// True when the participant runs with the DDS Security plugins.
  [[nodiscard]] bool secure() const noexcept { return participant_.secure(); }
  /// The partition this host's setpoint writers use: its own
  /// (proto/setpoint_partition.hpp, from its permissions grant's name) when
  /// secure, empty (the default partition) when plain.
  [[nodiscard]] const std::string& setpointPartition() const noexcept {
    return setpoint_partition_;
  }

 private:
  static dds_entity_t topic(dds_entity_t handle, const char* what);

  std::uint32_t domain_id_;
  proto::Participant participant_;
  std::string setpoint_partition_;
  dds_entity_t setpoint_topic_ = 0;
  dds_entity_t state_topic_ = 0;
  dds_entity_t status_topic_ = 0;
  dds_entity_t command_topic_ = 0;
  dds_entity_t teleop_status_topic_ = 0;
};

}  // namespace skillsynth::host::dds
