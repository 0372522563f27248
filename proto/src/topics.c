/* QoS of the skillsynth topics; the reasons are in proto/README.md. */
#include "skillsynth/proto/topics.h"

dds_qos_t* skillsynth_create_qos(skillsynth_qos_kind kind) {
  dds_qos_t* qos = dds_create_qos();
  if (qos == NULL) {
    return NULL;
  }
  switch (kind) {
    case SKILLSYNTH_QOS_SETPOINT:
      /* Only the newest setpoint matters: a retransmitted old one would arrive
       * after a newer one and be rejected as stale anyway. */
      dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
      dds_qset_deadline(qos, SKILLSYNTH_SETPOINT_DEADLINE_NS);
      break;
    case SKILLSYNTH_QOS_SETPOINT_READER:
      /* The controller's reader: a few samples deep, so a comms thread that
       * was not scheduled for a few of the owner's periods still sees each
       * one (the mailbox to the loop keeps only the newest anyway). */
      dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, SKILLSYNTH_SETPOINT_READER_DEPTH);
      dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
      dds_qset_deadline(qos, SKILLSYNTH_SETPOINT_DEADLINE_NS);
      break;
    case SKILLSYNTH_QOS_STATE_WRITER:
      dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
      break;
    case SKILLSYNTH_QOS_STATE_READER:
      dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, SKILLSYNTH_STATE_READER_DEPTH);
      dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
      break;
    case SKILLSYNTH_QOS_STATUS:
      dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
      break;
    case SKILLSYNTH_QOS_COMMAND:
      /* Commands are rare; KEEP_ALL + reliable: none is ever dropped. The
       * writer blocks (bounded) rather than overwrite an unsent command. */
      dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
      dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
      dds_qset_resource_limits(qos, 64, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
      break;
    default:
      break;
  }
  return qos;
}
