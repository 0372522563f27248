/* Topic names and QoS of the skillsynth DDS topics: the one place both sides
 * take them from, so the RT comms thread and the host tools cannot drift.
 * The reasons for each QoS are in proto/README.md. C API (compiled as C);
 * callable from any non-RT thread. */
#ifndef SKILLSYNTH_PROTO_TOPICS_H
#define SKILLSYNTH_PROTO_TOPICS_H

#include <dds/dds.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SKILLSYNTH_TOPIC_SETPOINT "skillsynth_JointSetpoint"
#define SKILLSYNTH_TOPIC_STATE "skillsynth_JointState"
#define SKILLSYNTH_TOPIC_STATUS "skillsynth_ControllerStatus"
#define SKILLSYNTH_TOPIC_COMMAND "skillsynth_ControllerCommand"
/** Host -> host (teleop -> console); QoS SKILLSYNTH_QOS_STATUS. */
#define SKILLSYNTH_TOPIC_TELEOP_STATUS "skillsynth_TeleopStatus"

/** Setpoint deadline, ns: offered by the writer, requested by the reader. */
#define SKILLSYNTH_SETPOINT_DEADLINE_NS ((dds_duration_t)100000000)
/** History depth of the controller's setpoint reader: the owner's samples
 *  queue there while the comms thread is not scheduled (non-owners never
 *  enter it: the topic filter rejects them first). */
#define SKILLSYNTH_SETPOINT_READER_DEPTH 8
/** History depth of a JointState reader that wants every sample (record, tests). */
#define SKILLSYNTH_STATE_READER_DEPTH 256

/** Which QoS to build. */
typedef enum skillsynth_qos_kind {
  SKILLSYNTH_QOS_SETPOINT = 0,       /**< best-effort, KEEP_LAST 1, deadline */
  SKILLSYNTH_QOS_STATE_WRITER = 1,   /**< best-effort, KEEP_LAST 1 */
  SKILLSYNTH_QOS_STATE_READER = 2,   /**< best-effort, KEEP_LAST SKILLSYNTH_STATE_READER_DEPTH */
  SKILLSYNTH_QOS_STATUS = 3,         /**< reliable, transient-local, KEEP_LAST 1 */
  SKILLSYNTH_QOS_COMMAND = 4,        /**< reliable, volatile, KEEP_ALL */
  SKILLSYNTH_QOS_SETPOINT_READER = 5 /**< the controller's: as SETPOINT, KEEP_LAST
                                          SKILLSYNTH_SETPOINT_READER_DEPTH */
} skillsynth_qos_kind;

/** A new QoS object for `kind` (reader and writer alike); free with dds_delete_qos.
 *  NULL only when out of memory. */
dds_qos_t* skillsynth_create_qos(skillsynth_qos_kind kind);

#ifdef __cplusplus
}
#endif

#endif /* SKILLSYNTH_PROTO_TOPICS_H */
