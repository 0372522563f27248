#pragma once
// Host side of the skillsynth DDS topics (proto/): one participant with the
// four topics, and typed readers and writers using the shared QoS
// (proto/include/skillsynth/proto/topics.h). Non-RT; errors throw
// std::runtime_error naming the DDS call.

#include <cstdint>
#include <string>

#include "skillsynth/base/monotonic_clock.hpp"
#include "skillsynth/proto/entity.hpp"

namespace skillsynth::host::dds {

/// CLOCK_MONOTONIC, ns: the clock of every stamp on the wire (base/monotonic_clock.hpp).
using base::monotonicNs;

/// A DDS participant on one domain with the skillsynth topics created.
class Domain {
 public:
  /// `domain_id`: the DDS domain (CYCLONEDDS_URI selects the interfaces).
  explicit Domain(std::uint32_t domain_id);

  [[nodiscard]] dds_entity_t participant() const noexcept { return participant_.get(); }
  [[nodiscard]] dds_entity_t setpointTopic() const noexcept { return setpoint_topic_; }
  [[nodiscard]] dds_entity_t stateTopic() const noexcept { return state_topic_; }
  [[nodiscard]] dds_entity_t statusTopic() const noexcept { return status_topic_; }
  [[nodiscard]] dds_entity_t commandTopic() const noexcept { return command_topic_; }
  [[nodiscard]] std::uint32_t domainId() const noexcept { return domain_id_; }

 private:
  std::uint32_t domain_id_;
  proto::Entity participant_;
  dds_entity_t setpoint_topic_ = 0;
  dds_entity_t state_topic_ = 0;
  dds_entity_t status_topic_ = 0;
  dds_entity_t command_topic_ = 0;
};

}  // namespace skillsynth::host::dds
