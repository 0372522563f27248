#include "skillsynth/host/dds/domain.hpp"

#include "skillsynth/proto/ControllerCommand.h"
#include "skillsynth/proto/ControllerStatus.h"
#include "skillsynth/proto/JointSetpoint.h"
#include "skillsynth/proto/JointState.h"
#include "skillsynth/proto/topics.h"

namespace skillsynth::host::dds {

Domain::Domain(std::uint32_t domain_id)
    : domain_id_(domain_id),
      participant_(dds_create_participant(domain_id, nullptr, nullptr), "dds_create_participant") {
  const dds_entity_t pp = participant_.get();
  setpoint_topic_ = proto::checkDds(dds_create_topic(pp, &skillsynth_proto_JointSetpoint_desc,
                                                     SKILLSYNTH_TOPIC_SETPOINT, nullptr, nullptr),
                                    "dds_create_topic(" SKILLSYNTH_TOPIC_SETPOINT ")");
  state_topic_ = proto::checkDds(dds_create_topic(pp, &skillsynth_proto_JointState_desc,
                                                  SKILLSYNTH_TOPIC_STATE, nullptr, nullptr),
                                 "dds_create_topic(" SKILLSYNTH_TOPIC_STATE ")");
  status_topic_ = proto::checkDds(dds_create_topic(pp, &skillsynth_proto_ControllerStatus_desc,
                                                   SKILLSYNTH_TOPIC_STATUS, nullptr, nullptr),
                                  "dds_create_topic(" SKILLSYNTH_TOPIC_STATUS ")");
  command_topic_ = proto::checkDds(dds_create_topic(pp, &skillsynth_proto_ControllerCommand_desc,
                                                    SKILLSYNTH_TOPIC_COMMAND, nullptr, nullptr),
                                   "dds_create_topic(" SKILLSYNTH_TOPIC_COMMAND ")");
}

}  // namespace skillsynth::host::dds
