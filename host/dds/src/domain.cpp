#include "skillsynth/host/dds/domain.hpp"

#include <stdexcept>
#include <string>

#include "skillsynth/proto/ControllerCommand.h"
#include "skillsynth/proto/ControllerStatus.h"
#include "skillsynth/proto/JointSetpoint.h"
#include "skillsynth/proto/JointState.h"
#include "skillsynth/proto/TeleopStatus.h"
#include "skillsynth/proto/setpoint_partition.hpp"
#include "skillsynth/proto/topics.h"

namespace skillsynth::host::dds {
namespace {

/// dds_create_topic, except that access control's refusal is kept as the
/// handle (negative) for the accessor to report.
dds_entity_t createTopic(dds_entity_t pp, const dds_topic_descriptor_t* desc, const char* name,
                         const char* what) {
  const dds_entity_t t = dds_create_topic(pp, desc, name, nullptr, nullptr);
  return t == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY ? t : proto::checkDds(t, what);
}

}  // namespace

dds_entity_t Domain::topic(dds_entity_t handle, const char* what) {
  if (handle < 0) {
    throw std::runtime_error(std::string("the ") + what + " topic: " + dds_strretcode(handle) +
                             " (this host's permissions grant neither publishing nor reading it)");
  }
  return handle;
}

Domain::Domain(std::uint32_t domain_id, const std::string& security_dir)
    : domain_id_(domain_id), participant_(domain_id, security_dir) {
  if (participant_.secure()) {
    setpoint_partition_ = proto::setpointPartitionOf(participant_.files().grant);
  }
  const dds_entity_t pp = participant_.get();
  setpoint_topic_ = createTopic(pp, &skillsynth_proto_JointSetpoint_desc, SKILLSYNTH_TOPIC_SETPOINT,
                                "dds_create_topic(" SKILLSYNTH_TOPIC_SETPOINT ")");
  state_topic_ = createTopic(pp, &skillsynth_proto_JointState_desc, SKILLSYNTH_TOPIC_STATE,
                             "dds_create_topic(" SKILLSYNTH_TOPIC_STATE ")");
  status_topic_ = createTopic(pp, &skillsynth_proto_ControllerStatus_desc, SKILLSYNTH_TOPIC_STATUS,
                              "dds_create_topic(" SKILLSYNTH_TOPIC_STATUS ")");
  command_topic_ =
      createTopic(pp, &skillsynth_proto_ControllerCommand_desc, SKILLSYNTH_TOPIC_COMMAND,
                  "dds_create_topic(" SKILLSYNTH_TOPIC_COMMAND ")");
  teleop_status_topic_ =
      createTopic(pp, &skillsynth_proto_TeleopStatus_desc, SKILLSYNTH_TOPIC_TELEOP_STATUS,
                  "dds_create_topic(" SKILLSYNTH_TOPIC_TELEOP_STATUS ")");
}

}  // namespace skillsynth::host::dds
