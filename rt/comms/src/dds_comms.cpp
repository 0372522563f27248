#include "skillsynth/rt/comms/dds_comms.hpp"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "ingress_gate.hpp"
#include "receive_threads.hpp"
#include "skillsynth/base/monotonic_clock.hpp"
#include "skillsynth/proto/entity.hpp"
#include "skillsynth/proto/participant.hpp"
#include "skillsynth/proto/setpoint_partition.hpp"
#include "skillsynth/proto/topics.h"
#include "skillsynth/rt/setpoint_validator.hpp"
#include "wire.hpp"

namespace skillsynth::rt {

namespace {

using proto::Entity;

using base::monotonicNs;

/// Samples taken per dds_take call; deserialised into these fixed buffers.
constexpr std::size_t kTakeBatch = 8;
/// dds_take calls per reader per wake-up: the comms thread's work per wake-up
/// is bounded whatever arrives (the topic filters bound it per writer), so
/// it always gets back to the state ring and the status.
constexpr std::size_t kTakesPerWake = 2;
/// Counter-only status changes (rejections, receptions) publish at most this
/// often: a flood must not turn into a status flood.
constexpr std::int64_t kCounterStatusIntervalNs = 20'000'000;
/// Accepted setpoints remembered to stamp JointState.setpoint_received_ns.
constexpr std::size_t kReceivedHistory = 64;
/// A reader being replaced is kept at most this long after its successor
/// exists, waiting for the successor to deliver the stream of the writer it
/// serves (a silent writer must not keep two readers).
constexpr std::int64_t kReaderHandoverNs = 3'000'000'000;
/// And at least this long after the successor delivered the writer's first
/// sample: the time the writer's side of the match may still take. Measured
/// under stress-ng --cpu 2 (45 hand-overs): the host's writer matched the new
/// reader up to 92 ms after the new reader had delivered its first sample.
/// A writer silent through the old reader this long after the successor
/// exists has no stream to lose: the old reader goes then.
constexpr std::int64_t kWriterMatchAllowanceNs = 1'000'000'000;
/// After the old reader is gone, copies of samples it stored may still be on
/// their way to the remaining reader (a delivering thread preempted between
/// the two): the gate goes on recognising them this long.
constexpr std::int64_t kDuplicateGraceNs = 1'000'000'000;
/// Tries to learn the partition of a new owner's writer (one per wake-up).
constexpr int kPartitionLookups = 50;

/// The status fields whose change triggers an immediate publication.
struct Significant {
  SafetyState state = SafetyState::kInit;
  FaultCode fault = FaultCode::kNone;
  std::uint32_t fault_joint = 0;
  std::uint64_t last_command_sequence = 0;
  std::uint64_t command_results = 0;
  std::uint64_t owner = 0;
  std::uint32_t referenced_mask = 0;
  bool operator==(const Significant&) const = default;
};

/// Counters whose change publishes a status, at most every kCounterStatusIntervalNs.
struct CounterChange {
  std::uint64_t received = 0;
  std::uint64_t rejected = 0;
  std::uint64_t commands_rejected = 0;
  bool operator==(const CounterChange&) const = default;
};

/// A forwarded command's writer, to count the loop's verdict on it per writer.
struct ForwardedCommand {
  std::uint64_t sequence = 0;
  comms::WriterSlot* slot = nullptr;
};
constexpr std::size_t kForwardedHistory = 32;

bool setpointFilter(const void* sample, const dds_sample_info_t* info, void* arg) {
  return static_cast<comms::IngressGate*>(arg)->admitSetpoint(
      *static_cast<const skillsynth_proto_JointSetpoint*>(sample), info->publication_handle,
      monotonicNs());
}

/// True when `reader` matches the writer with publication handle `writer`.
bool matches(dds_entity_t reader, std::uint64_t writer) noexcept {
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, writer);
  if (ep == nullptr) {
    return false;
  }
  dds_builtintopic_free_endpoint(ep);
  return true;
}

/// The one partition of a writer `reader` matches; "" when it has none, more
/// than one, or is not matched.
std::string partitionOf(dds_entity_t reader, std::uint64_t writer) {
  std::string partition;
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, writer);
  if (ep == nullptr) {
    return partition;
  }
  std::uint32_t n = 0;
  char** names = nullptr;
  if (dds_qget_partition(ep->qos, &n, &names) && n == 1 && names != nullptr) {
    partition = names[0];
  }
  for (std::uint32_t i = 0; names != nullptr && i < n; ++i) {
    dds_free(names[i]);
  }
  dds_free(names);
  dds_builtintopic_free_endpoint(ep);
  return partition;
}

bool commandFilter(const void* sample, const dds_sample_info_t* info, void* arg) {
  return static_cast<comms::IngressGate*>(arg)->admitCommand(
      *static_cast<const skillsynth_proto_ControllerCommand*>(sample), info->publication_handle,
      monotonicNs());
}

void copyGuid(const dds_guid_t& in, std::uint8_t (&out)[16]) noexcept {
  for (std::size_t i = 0; i < 16; ++i) {
    out[i] = in.v[i];
  }
}

const DdsCommsOptions& checked(const DdsCommsOptions& options) {
  if (options.state_decimation == 0) {
    throw std::invalid_argument("DDS comms: state decimation must be >= 1");
  }
  if (!(options.status_rate_hz > 0.0)) {
    throw std::invalid_argument("DDS comms: status rate must be > 0 Hz");
  }
  if (!(options.setpoint_rate_hz > 0.0) || !(options.command_rate_hz > 0.0) ||
      options.setpoint_burst == 0 || options.command_burst == 0) {
    throw std::invalid_argument("DDS comms: rate limits must be > 0");
  }
  if (options.poll_period_ns <= 0) {
    throw std::invalid_argument("DDS comms: poll period must be > 0");
  }
  if (options.receive_priority < 0 || options.receive_priority > 99) {
    throw std::invalid_argument("DDS comms: receive thread priority must be 0..99");
  }
  return options;
}

void copyLatency(const LatencySummary& in, skillsynth_proto_LatencySummary& out) noexcept {
  out.p50_us = in.p50_us;
  out.p99_us = in.p99_us;
  out.max_us = in.max_us;
}

}  // namespace

struct DdsComms::Impl {
  Impl(ControllerChannels& ch, const hal::RobotConfig& config, const DdsCommsOptions& opts)
      : channels(ch),
        robot(config.name),
        limits(setpointLimitsFrom(config)),
        options(checked(opts)),
        period_ns(config.period_ns),
        gate(config.name, limits,
             comms::IngressRates{
                 comms::RateLimit::of(options.setpoint_rate_hz, options.setpoint_burst),
                 comms::RateLimit::of(options.command_rate_hz, options.command_burst)}) {
    if (robot.size() >= sizeof(skillsynth_proto_RobotId)) {
      throw std::invalid_argument("DDS comms: robot name '" + robot + "' longer than " +
                                  std::to_string(sizeof(skillsynth_proto_RobotId) - 1));
    }
    status_msg = skillsynth_proto_ControllerStatus{};
    wire::copyText(status_msg.robot_id, robot);
    status_msg.period_ns = period_ns;
    status_msg.joint_count = limits.joint_count;
    for (std::size_t i = 0; i < config.actuators.size(); ++i) {
      wire::copyText(status_msg.joint_names[i], config.actuators[i].name);
    }
    status_period_ns = static_cast<std::int64_t>(1e9 / options.status_rate_hz);
  }

  void createEntities();
  /// A setpoint reader (with the listener in kListener), in `partition`
  /// (nullptr: the default one); the handle or a negative DDS error.
  [[nodiscard]] dds_entity_t newSetpointReader(const char* partition) noexcept;
  /// Comms thread: a secure controller's setpoint reader follows the stream
  /// owner (proto/setpoint_partition.hpp): the open partition wildcard while
  /// nobody owns the stream, the owner's partition once a writer owns it.
  /// The new reader is created first and the old one deleted only once the
  /// new one has delivered a sample of the writer the old one served at or
  /// beyond the newest the old one delivered, and kWriterMatchAllowanceNs
  /// has passed since its first (or after kReaderHandoverNs in any case).
  /// Neither that the new reader matches the writer nor that it delivers is
  /// proof that the writer serves it: both are the reader's side of the
  /// match. Cyclone hands what arrives from a writer to every local reader
  /// matching it, so the new reader delivers while the writer still sends
  /// only for the old one, and deleting the old one then lost samples until
  /// the writer matched the new one. The writer's side is not visible here
  /// (Cyclone 0.10.2 has no API for it), hence the allowance. Meanwhile both
  /// readers store each sample and the gate takes one copy. The deletion
  /// loses nothing only because the governance does not protect the setpoint
  /// payload on its own (toolchain/security/make-pki): Cyclone decrypts a
  /// protected payload through the writer's first matched reader, the old
  /// one, and drops a sample arriving between its removal from the entity
  /// index and its unmatching on the garbage collector's thread
  /// (docs/security.md, Flood).
  void followOwner(std::int64_t now_ns) noexcept;
  void run() noexcept;
  void runSetpointThread() noexcept;
  /// `reader`: the setpoint reader's handle, passed in rather than read from
  /// setpoint_reader, so a listener call never touches the Entity that
  /// stop() resets (its deletion waits for the call, but inside Cyclone,
  /// where ThreadSanitizer cannot see it).
  void takeSetpoints(dds_entity_t reader) noexcept;
  void takeCommands() noexcept;
  void drainStates() noexcept;
  void maybePublishStatus(std::int64_t now_ns) noexcept;
  void followLoop() noexcept;
  void refuseCommand(const skillsynth_proto_ControllerCommand& msg, comms::WriterSlot* slot,
                     CommandRefusal why) noexcept;
  [[nodiscard]] CommandRefusal judgeCommand(const skillsynth_proto_ControllerCommand& msg,
                                            std::int64_t now_ns) const noexcept;
  void fillWriters(skillsynth_proto_ControllerStatus& m) noexcept;
  [[nodiscard]] std::int64_t receivedNs(std::uint64_t sequence) const noexcept;

  ControllerChannels& channels;
  const std::string robot;
  const SetpointLimits limits;
  const DdsCommsOptions options;
  const std::int64_t period_ns;
  std::int64_t status_period_ns = 100'000'000;
  comms::IngressGate gate;  // the topic filters' argument: outlives the readers

  std::unique_ptr<proto::Participant> participant;  // plain or secure (options.security_dir)
  Entity setpoint_reader;
  Entity command_reader;
  // followOwner's (comms thread only).
  dds_entity_t setpoint_topic = 0;
  bool narrowing = false;          // secure, with per-host partitions, listener take
  std::string reader_partition;    // setpoint_reader's partition
  std::uint64_t narrowed_for = 0;  // the owner setpoint_reader was chosen for
  int partition_lookups = 0;       // tries for the current owner's partition
  Entity retiring_reader;          // the previous reader, until handed over
  std::uint64_t retire_writer = 0;
  std::int64_t retire_by_ns = 0;
  std::int64_t handover_from_ns = 0;
  std::int64_t duplicates_until_ns = 0;  // 0: the gate is not told of copies
  // The hand-over's evidence, written by the setpoint-taking threads (under
  // take_mutex), read by the comms thread: the newest sequence of
  // handover_writer taken through the retiring reader and through the other.
  std::atomic<dds_entity_t> handover_old{0};  // 0: no hand-over
  std::atomic<std::uint64_t> handover_writer{0};
  std::atomic<std::uint64_t> newest_via_old{0};
  std::atomic<std::uint64_t> newest_via_new{0};
  std::atomic<std::int64_t> first_via_new_ns{0};
  // Two readers' listeners may run at once while one retires: one taker.
  std::mutex take_mutex;
  Entity state_writer;
  Entity status_writer;
  Entity waitset;
  Entity guard;
  std::thread thread;
  std::atomic<bool> stop_requested{false};

  // Counters: written by the comms thread, read by any.
  std::atomic<std::uint64_t> commands_received{0};
  std::atomic<std::uint64_t> commands_rejected{0};
  std::atomic<std::uint64_t> states_published{0};
  std::atomic<std::uint64_t> statuses_published{0};
  // The setpoint-taking thread's: accepted setpoints the loop never took,
  // because a newer one reached the mailbox within the same control period.
  std::atomic<std::uint64_t> setpoints_superseded{0};

  // Comms thread only.
  std::uint64_t seen_enable_epoch = 0;
  std::uint64_t seen_loop_results = 0;
  CommandOutcomeLog results;  // what the status reports: comms refusals and the loop's verdicts
  std::array<ForwardedCommand, kForwardedHistory> forwarded{};
  std::size_t forwarded_next = 0;
  std::array<dds_guid_t, comms::WriterTable::kCapacity> writer_guid{};
  std::array<std::uint8_t, comms::WriterTable::kCapacity> guid_lookups{};
  std::array<bool, comms::WriterTable::kCapacity> guid_known{};
  CounterChange last_counters{};
  std::uint64_t last_command_sequence_received = 0;
  std::int64_t last_command_received_ns = 0;
  // Written by the setpoint-taking thread, read by the comms thread
  // (receivedNs): a sequence, its stamp, the sequence again (seqlock-like,
  // so a slot overwritten while read is skipped, never mismatched).
  std::array<std::atomic<std::uint64_t>, kReceivedHistory> received_sequence{};
  std::array<std::atomic<std::int64_t>, kReceivedHistory> received_ns{};
  std::size_t received_next = 0;          // the taking thread's
  std::thread setpoint_thread;            // SetpointTake::kThread
  comms::ReceiveThreads receive_threads;  // options.receive_priority
  Entity setpoint_waitset;
  Entity setpoint_guard;
  std::uint64_t state_counter = 0;
  StatusSnapshot snapshot{};
  Significant last_significant{};
  bool status_published_once = false;
  std::int64_t last_status_ns = 0;
  std::array<skillsynth_proto_JointSetpoint, kTakeBatch> setpoint_buf{};
  std::array<skillsynth_proto_ControllerCommand, kTakeBatch> command_buf{};
  skillsynth_proto_JointState state_msg{};
  skillsynth_proto_ControllerStatus status_msg{};
};

void DdsComms::Impl::createEntities() {
  participant = std::make_unique<proto::Participant>(options.domain_id, options.security_dir);
  const dds_entity_t pp = participant->get();
  setpoint_topic = proto::checkDds(dds_create_topic(pp, &skillsynth_proto_JointSetpoint_desc,
                                                    SKILLSYNTH_TOPIC_SETPOINT, nullptr, nullptr),
                                   "dds_create_topic(" SKILLSYNTH_TOPIC_SETPOINT ")");
  const dds_entity_t command_topic =
      proto::checkDds(dds_create_topic(pp, &skillsynth_proto_ControllerCommand_desc,
                                       SKILLSYNTH_TOPIC_COMMAND, nullptr, nullptr),
                      "dds_create_topic(" SKILLSYNTH_TOPIC_COMMAND ")");
  // The filters run before a sample enters a reader's history (the topics
  // are this participant's own, used by these readers only; set before the
  // readers exist, as Cyclone requires).
  dds_topic_filter filter{};
  filter.mode = DDS_TOPIC_FILTER_SAMPLE_SAMPLEINFO_ARG;
  filter.arg = &gate;
  filter.f.sample_sampleinfo_arg = setpointFilter;
  proto::checkDds(dds_set_topic_filter_extended(setpoint_topic, &filter),
                  "dds_set_topic_filter_extended(setpoint)");
  filter.f.sample_sampleinfo_arg = commandFilter;
  proto::checkDds(dds_set_topic_filter_extended(command_topic, &filter),
                  "dds_set_topic_filter_extended(command)");
  const dds_entity_t state_topic =
      proto::checkDds(dds_create_topic(pp, &skillsynth_proto_JointState_desc,
                                       SKILLSYNTH_TOPIC_STATE, nullptr, nullptr),
                      "dds_create_topic(" SKILLSYNTH_TOPIC_STATE ")");
  const dds_entity_t status_topic =
      proto::checkDds(dds_create_topic(pp, &skillsynth_proto_ControllerStatus_desc,
                                       SKILLSYNTH_TOPIC_STATUS, nullptr, nullptr),
                      "dds_create_topic(" SKILLSYNTH_TOPIC_STATUS ")");

  if (participant->secure() && options.setpoint_take == SetpointTake::kListener) {
    const dds_entity_t r = newSetpointReader(proto::kSetpointPartitionAny);
    if (r > 0) {
      setpoint_reader = Entity(r, "dds_create_reader(setpoint)");
      reader_partition = proto::kSetpointPartitionAny;
      narrowing = true;
      if (participant->files().setpoint_payload_protected) {
        std::fprintf(stderr,
                     "skillsynth-rt: warning: %s protects the setpoint payload on its own "
                     "(data_protection_kind): Cyclone DDS 0.10.2 may then drop a setpoint each "
                     "time the setpoint reader follows a new owner; make the governance again "
                     "with toolchain/security/make-pki, for every participant "
                     "(docs/security.md, Flood)\n",
                     participant->files().governance.c_str());
      }
    } else {
      std::fprintf(stderr,
                   "skillsynth-rt: warning: %s: the controller's grant names no setpoint "
                   "partition (%s, a folder made before them): setpoints are read in the "
                   "default partition, where a permitted host that does not own the stream "
                   "still reaches the controller (docs/security.md, Flood)\n",
                   participant->files().permissions.c_str(), dds_strretcode(r));
    }
  }
  if (setpoint_reader.get() == 0) {
    setpoint_reader = Entity(newSetpointReader(nullptr), "dds_create_reader(setpoint)");
  }
  {
    const proto::Qos qos(skillsynth_create_qos(SKILLSYNTH_QOS_COMMAND));
    command_reader = Entity(dds_create_reader(pp, command_topic, qos.get(), nullptr),
                            "dds_create_reader(command)");
  }
  {
    const proto::Qos qos(skillsynth_create_qos(SKILLSYNTH_QOS_STATE_WRITER));
    state_writer =
        Entity(dds_create_writer(pp, state_topic, qos.get(), nullptr), "dds_create_writer(state)");
  }
  {
    const proto::Qos qos(skillsynth_create_qos(SKILLSYNTH_QOS_STATUS));
    status_writer = Entity(dds_create_writer(pp, status_topic, qos.get(), nullptr),
                           "dds_create_writer(status)");
  }
  waitset = Entity(dds_create_waitset(pp), "dds_create_waitset");
  guard = Entity(dds_create_guardcondition(pp), "dds_create_guardcondition");
  const dds_entity_t setpoint_cond = proto::checkDds(
      dds_create_readcondition(setpoint_reader.get(), DDS_ANY_STATE), "dds_create_readcondition");
  const dds_entity_t command_cond = proto::checkDds(
      dds_create_readcondition(command_reader.get(), DDS_ANY_STATE), "dds_create_readcondition");
  if (options.setpoint_take == SetpointTake::kThread) {
    setpoint_waitset = Entity(dds_create_waitset(pp), "dds_create_waitset(setpoint)");
    setpoint_guard = Entity(dds_create_guardcondition(pp), "dds_create_guardcondition(setpoint)");
    proto::checkDds(dds_waitset_attach(setpoint_waitset.get(), setpoint_cond, setpoint_cond),
                    "dds_waitset_attach(setpoint)");
    proto::checkDds(
        dds_waitset_attach(setpoint_waitset.get(), setpoint_guard.get(), setpoint_guard.get()),
        "dds_waitset_attach(setpoint guard)");
  } else if (options.setpoint_take == SetpointTake::kCommsThread) {
    proto::checkDds(dds_waitset_attach(waitset.get(), setpoint_cond, setpoint_cond),
                    "dds_waitset_attach");
  }
  proto::checkDds(dds_waitset_attach(waitset.get(), command_cond, command_cond),
                  "dds_waitset_attach");
  proto::checkDds(dds_waitset_attach(waitset.get(), guard.get(), guard.get()),
                  "dds_waitset_attach");
}

dds_entity_t DdsComms::Impl::newSetpointReader(const char* partition) noexcept {
  dds_qos_t* qos = skillsynth_create_qos(SKILLSYNTH_QOS_SETPOINT_READER);
  if (qos == nullptr) {
    return DDS_RETCODE_OUT_OF_RESOURCES;
  }
  if (partition != nullptr) {
    dds_qset_partition1(qos, partition);
  }
  dds_listener_t* listener = nullptr;
  if (options.setpoint_take == SetpointTake::kListener) {
    // Called on Cyclone's delivery thread for each sample that passed the
    // topic filter; takeSetpoints is bounded and allocation-free.
    listener = dds_create_listener(this);
    dds_lset_data_available(listener, [](dds_entity_t reader, void* arg) {
      static_cast<DdsComms::Impl*>(arg)->takeSetpoints(reader);
    });
  }
  const dds_entity_t reader = dds_create_reader(participant->get(), setpoint_topic, qos, listener);
  if (listener != nullptr) {
    dds_delete_listener(listener);  // the reader keeps its own copy
  }
  dds_delete_qos(qos);
  return reader;
}

void DdsComms::Impl::followOwner(std::int64_t now_ns) noexcept {
  if (!narrowing) {
    return;
  }
  if (retiring_reader.get() != 0) {
    const std::uint64_t via_new = newest_via_new.load(std::memory_order_acquire);
    const std::uint64_t via_old = newest_via_old.load(std::memory_order_acquire);
    const bool caught_up =
        via_new != 0 && via_new >= via_old &&
        now_ns - first_via_new_ns.load(std::memory_order_acquire) >= kWriterMatchAllowanceNs;
    const bool silent =
        via_old == 0 && via_new == 0 && now_ns - handover_from_ns >= kWriterMatchAllowanceNs;
    if (now_ns < retire_by_ns && !caught_up && !silent &&
        matches(retiring_reader.get(), retire_writer)) {
      return;  // the writer may not serve the new reader yet
    }
    if (via_old != 0 && via_new == 0 && now_ns >= retire_by_ns) {
      std::fprintf(stderr,
                   "skillsynth-rt: setpoint reader in partition %s delivered nothing of the "
                   "stream in %lld s: the previous reader goes anyway\n",
                   reader_partition.c_str(),
                   static_cast<long long>(kReaderHandoverNs / 1'000'000'000));
    }
    retiring_reader.reset();  // waits for a listener call in progress
    handover_old.store(0, std::memory_order_release);
    duplicates_until_ns = now_ns + kDuplicateGraceNs;
    std::fprintf(stderr, "skillsynth-rt: setpoints read in partition %s\n",
                 reader_partition.c_str());
  }
  if (duplicates_until_ns != 0 && now_ns >= duplicates_until_ns) {
    gate.setDuplicateReaders(false);
    duplicates_until_ns = 0;
  }
  const std::uint64_t owner = gate.owner();
  if (owner == narrowed_for) {
    return;
  }
  std::string want = proto::kSetpointPartitionAny;
  if (owner != 0) {
    want = partitionOf(setpoint_reader.get(), owner);
    if (!proto::isHostSetpointPartition(want)) {
      // Not (yet) known, or a writer without a host partition: keep the reader.
      if (want.empty() && ++partition_lookups < kPartitionLookups) {
        return;
      }
      narrowed_for = owner;
      partition_lookups = 0;
      return;
    }
  }
  partition_lookups = 0;
  if (want == reader_partition) {
    narrowed_for = owner;
    return;
  }
  // All before the new reader exists: it may deliver while it is made.
  retire_writer = owner != 0 ? owner : narrowed_for;
  handover_writer.store(retire_writer, std::memory_order_relaxed);
  newest_via_old.store(0, std::memory_order_relaxed);
  newest_via_new.store(0, std::memory_order_relaxed);
  first_via_new_ns.store(0, std::memory_order_relaxed);
  handover_old.store(setpoint_reader.get(), std::memory_order_release);
  gate.setDuplicateReaders(true);
  duplicates_until_ns = 0;
  const dds_entity_t reader = newSetpointReader(want.c_str());
  if (reader <= 0) {
    std::fprintf(stderr, "skillsynth-rt: setpoint reader for partition %s: %s (keeping %s)\n",
                 want.c_str(), dds_strretcode(reader), reader_partition.c_str());
    handover_old.store(0, std::memory_order_release);
    duplicates_until_ns = now_ns + kDuplicateGraceNs;
    narrowed_for = owner;
    return;
  }
  handover_from_ns = now_ns;
  retire_by_ns = now_ns + kReaderHandoverNs;
  retiring_reader = std::move(setpoint_reader);
  setpoint_reader = Entity(reader, "dds_create_reader(setpoint)");
  reader_partition = want;
  narrowed_for = owner;
}

void DdsComms::Impl::run() noexcept {
  // The comms thread must never compete with the RT loop: force SCHED_OTHER
  // even when the creating thread was already real-time.
  sched_param param{};
  param.sched_priority = 0;
  (void)pthread_setschedparam(pthread_self(), SCHED_OTHER, &param);
  (void)pthread_setname_np(pthread_self(), "ss-dds-comms");

  while (!stop_requested.load(std::memory_order_acquire)) {
    std::array<dds_attach_t, 4> triggered{};
    (void)dds_waitset_wait(waitset.get(), triggered.data(), triggered.size(),
                           static_cast<dds_duration_t>(options.poll_period_ns));
    // Take unconditionally: cheap when empty, and no trigger can be missed.
    followLoop();
    followOwner(monotonicNs());
    if (options.setpoint_take == SetpointTake::kCommsThread) {
      takeSetpoints(setpoint_reader.get());
    }
    takeCommands();
    drainStates();
    maybePublishStatus(monotonicNs());
  }
}

void DdsComms::Impl::runSetpointThread() noexcept {
  // Above every SCHED_OTHER thread on its CPUs (the builds and jobs of a
  // shared box), so a setpoint is taken as soon as it arrives; the RT CPU is
  // not among them (the main thread's mask), so it never delays the loop.
  if (options.setpoint_priority > 0) {
    sched_param param{};
    param.sched_priority = options.setpoint_priority;
    (void)pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  }
  (void)pthread_setname_np(pthread_self(), "ss-dds-setpoint");
  while (!stop_requested.load(std::memory_order_acquire)) {
    std::array<dds_attach_t, 2> triggered{};
    (void)dds_waitset_wait(setpoint_waitset.get(), triggered.data(), triggered.size(),
                           DDS_INFINITY);
    takeSetpoints(setpoint_reader.get());
  }
}

void DdsComms::Impl::followLoop() noexcept {
  (void)channels.status.read(snapshot);  // keeps the previous one when nothing new
  if (snapshot.enable_epoch != seen_enable_epoch) {
    // An accepted enable: the stream goes to whoever streams next, from any
    // sequence (proto/README.md, stream ownership).
    seen_enable_epoch = snapshot.enable_epoch;
    gate.openStream();
  }
  const CommandOutcomeLog& loop = snapshot.commands;
  std::uint64_t i = seen_loop_results;
  if (loop.total > CommandOutcomeLog::kCapacity && i < loop.total - CommandOutcomeLog::kCapacity) {
    i = loop.total - CommandOutcomeLog::kCapacity;  // more than the log holds since last time
  }
  for (; i < loop.total; ++i) {
    const CommandOutcome& outcome = loop.at(i);
    results.record(outcome);
    if (!outcome.accepted()) {
      commands_rejected.fetch_add(1, std::memory_order_relaxed);
    }
    for (ForwardedCommand& f : forwarded) {
      if (f.sequence == outcome.sequence && f.sequence != 0) {
        gate.writers().count(f.slot, outcome.accepted() ? comms::WriterCount::kAccepted
                                                        : comms::WriterCount::kCommandRefused);
        f.sequence = 0;
        break;
      }
    }
  }
  seen_loop_results = loop.total;
}

void DdsComms::Impl::takeSetpoints(dds_entity_t reader) noexcept {
  const std::lock_guard<std::mutex> lock(take_mutex);
  const dds_entity_t old_reader = handover_old.load(std::memory_order_acquire);
  for (std::size_t take = 0; take < kTakesPerWake; ++take) {
    std::array<void*, kTakeBatch> ptrs{};
    std::array<dds_sample_info_t, kTakeBatch> infos{};
    for (std::size_t i = 0; i < kTakeBatch; ++i) {
      ptrs[i] = &setpoint_buf[i];
    }
    const dds_return_t n = dds_take(reader, ptrs.data(), infos.data(), kTakeBatch, kTakeBatch);
    if (n <= 0) {
      return;
    }
    const std::int64_t now_ns = monotonicNs();
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) {
        continue;  // instance disposed/unregistered: a host went away
      }
      const skillsynth_proto_JointSetpoint& sample = setpoint_buf[i];
      if (!gate.addresses(sample.robot_id)) {
        continue;  // another controller's stream (the filter dropped it already)
      }
      if (old_reader != 0 &&
          infos[i].publication_handle == handover_writer.load(std::memory_order_relaxed)) {
        std::atomic<std::uint64_t>& newest = reader == old_reader ? newest_via_old : newest_via_new;
        if (reader != old_reader && newest_via_new.load(std::memory_order_relaxed) == 0) {
          first_via_new_ns.store(now_ns, std::memory_order_relaxed);  // before newest: release
        }
        if (sample.sequence_number > newest.load(std::memory_order_relaxed)) {
          newest.store(sample.sequence_number, std::memory_order_release);
        }
      }
      Setpoint setpoint;
      wire::fromWire(sample, setpoint);
      if (!gate.takeSetpoint(setpoint, infos[i].publication_handle)) {
        continue;
      }
      if (channels.setpoints.write(setpoint)) {
        setpoints_superseded.fetch_add(1, std::memory_order_relaxed);
      }
      received_sequence[received_next].store(0, std::memory_order_relaxed);
      received_ns[received_next].store(now_ns, std::memory_order_release);
      received_sequence[received_next].store(setpoint.sequence, std::memory_order_release);
      received_next = (received_next + 1) % kReceivedHistory;
    }
    if (static_cast<std::size_t>(n) < kTakeBatch) {
      return;
    }
  }
}

CommandRefusal DdsComms::Impl::judgeCommand(const skillsynth_proto_ControllerCommand& msg,
                                            std::int64_t now_ns) const noexcept {
  if (msg.kind > skillsynth_proto_COMMAND_HOME) {
    return CommandRefusal::kUnknownKind;
  }
  if (msg.sequence_number == 0) {
    return CommandRefusal::kBadSequence;
  }
  const bool names_robot = msg.robot_id[0] != '\0';
  if (!names_robot &&
      (msg.kind == skillsynth_proto_COMMAND_ENABLE || msg.kind == skillsynth_proto_COMMAND_RESET ||
       msg.kind == skillsynth_proto_COMMAND_HOME)) {
    return CommandRefusal::kRobotIdRequired;  // never a broadcast enable, reset or home
  }
  if (msg.kind == skillsynth_proto_COMMAND_ESTOP) {
    return CommandRefusal::kNone;  // a late estop still only stops
  }
  if (msg.valid_until_ns == 0) {
    return CommandRefusal::kNoLifespan;
  }
  if (now_ns > msg.valid_until_ns) {
    return CommandRefusal::kExpired;
  }
  if (msg.valid_until_ns - now_ns > skillsynth_proto_COMMAND_MAX_LIFESPAN_NS) {
    return CommandRefusal::kLifespanTooLong;
  }
  return CommandRefusal::kNone;
}

void DdsComms::Impl::refuseCommand(const skillsynth_proto_ControllerCommand& msg,
                                   comms::WriterSlot* slot, CommandRefusal why) noexcept {
  CommandOutcome outcome;
  outcome.sequence = msg.sequence_number;
  outcome.kind = msg.kind;
  outcome.refusal = why;
  outcome.state = snapshot.state;
  results.record(outcome);
  gate.writers().count(slot, comms::WriterCount::kCommandRefused);
  commands_rejected.fetch_add(1, std::memory_order_relaxed);
}

void DdsComms::Impl::takeCommands() noexcept {
  for (std::size_t take = 0; take < kTakesPerWake; ++take) {
    std::array<void*, kTakeBatch> ptrs{};
    std::array<dds_sample_info_t, kTakeBatch> infos{};
    for (std::size_t i = 0; i < kTakeBatch; ++i) {
      ptrs[i] = &command_buf[i];
    }
    const dds_return_t n =
        dds_take(command_reader.get(), ptrs.data(), infos.data(), kTakeBatch, kTakeBatch);
    if (n <= 0) {
      return;
    }
    const std::int64_t now_ns = monotonicNs();
    for (dds_return_t i = 0; i < n; ++i) {
      const skillsynth_proto_ControllerCommand& msg = command_buf[i];
      if (!infos[i].valid_data || !gate.addresses(msg.robot_id)) {
        continue;
      }
      commands_received.fetch_add(1, std::memory_order_relaxed);
      comms::WriterSlot* slot =
          gate.writers().slotFor(infos[i].publication_handle, comms::WriterTopic::kCommand);
      CommandRefusal why = judgeCommand(msg, now_ns);
      Command command;
      if (why == CommandRefusal::kNone && !wire::fromWire(msg, command)) {
        why = CommandRefusal::kUnknownKind;
      }
      if (why == CommandRefusal::kNone && !channels.commands.tryPush(command)) {
        why = CommandRefusal::kQueueFull;
      }
      if (why != CommandRefusal::kNone) {
        refuseCommand(msg, slot, why);
        continue;
      }
      forwarded[forwarded_next] = {command.sequence, slot};
      forwarded_next = (forwarded_next + 1) % kForwardedHistory;
      last_command_sequence_received = command.sequence;
      last_command_received_ns = now_ns;
    }
    if (static_cast<std::size_t>(n) < kTakeBatch) {
      return;
    }
  }
}

std::int64_t DdsComms::Impl::receivedNs(std::uint64_t sequence) const noexcept {
  if (sequence == 0) {
    return 0;
  }
  for (std::size_t i = 0; i < kReceivedHistory; ++i) {
    if (received_sequence[i].load(std::memory_order_acquire) == sequence) {
      const std::int64_t ns = received_ns[i].load(std::memory_order_acquire);
      if (received_sequence[i].load(std::memory_order_acquire) == sequence) {
        return ns;
      }
    }
  }
  return 0;
}

void DdsComms::Impl::drainStates() noexcept {
  StateSample sample;
  while (channels.states.tryPop(sample)) {
    if (state_counter++ % options.state_decimation != 0) {
      continue;
    }
    wire::toWire(sample, robot, receivedNs(sample.setpoint_sequence), state_msg);
    if (dds_write(state_writer.get(), &state_msg) >= 0) {
      states_published.fetch_add(1, std::memory_order_relaxed);
    }
  }
}

void DdsComms::Impl::fillWriters(skillsynth_proto_ControllerStatus& m) noexcept {
  const std::uint64_t owner = gate.owner();
  comms::WriterTable& table = gate.writers();
  if (table.wanted()) {
    // The table is full and a new writer waits: release the slots of writers
    // that are no longer matched (a `skillsynth command` that ended, a host
    // that went away). The owner's slot is kept while it owns.
    table.clearWanted();
    for (std::size_t i = 0; i < comms::WriterTable::kCapacity; ++i) {
      const comms::WriterSlot& slot = table.at(i);
      const std::uint64_t handle = slot.handle.load(std::memory_order_acquire);
      if (handle == 0 || handle == owner) {
        continue;
      }
      const dds_entity_t reader =
          static_cast<comms::WriterTopic>(slot.topic.load(std::memory_order_relaxed)) ==
                  comms::WriterTopic::kCommand
              ? command_reader.get()
              : setpoint_reader.get();
      dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, handle);
      if (ep != nullptr) {
        dds_builtintopic_free_endpoint(ep);
        continue;
      }
      table.release(i);
      guid_known[i] = false;
      guid_lookups[i] = 0;
      writer_guid[i] = dds_guid_t{};
    }
  }
  std::memset(m.stream_owner, 0, sizeof(m.stream_owner));
  for (std::size_t i = 0; i < comms::WriterTable::kCapacity; ++i) {
    const comms::WriterSlot& slot = gate.writers().at(i);
    skillsynth_proto_WriterCounters& w = m.writers[i];
    const std::uint64_t handle = slot.handle.load(std::memory_order_acquire);
    if (handle == 0) {
      w = skillsynth_proto_WriterCounters{};
      continue;
    }
    const auto topic = static_cast<comms::WriterTopic>(slot.topic.load(std::memory_order_relaxed));
    // The GUID names the writer to the hosts (the handle is this process's
    // own); looked up once per writer, a few tries while discovery settles.
    constexpr std::uint8_t kMaxLookups = 5;
    if (!guid_known[i] && guid_lookups[i] < kMaxLookups) {
      ++guid_lookups[i];
      const dds_entity_t reader =
          topic == comms::WriterTopic::kCommand ? command_reader.get() : setpoint_reader.get();
      dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, handle);
      if (ep != nullptr) {
        writer_guid[i] = ep->key;
        guid_known[i] = true;
        dds_builtintopic_free_endpoint(ep);
      }
    }
    copyGuid(writer_guid[i], w.guid);
    w.topic = static_cast<std::uint8_t>(topic);
    w.owner = handle == owner;
    if (w.owner) {
      copyGuid(writer_guid[i], m.stream_owner);
    }
    w.accepted = slot.count(comms::WriterCount::kAccepted);
    w.rejected_not_owner = slot.count(comms::WriterCount::kNotOwner);
    w.rejected_rate_limited = slot.count(comms::WriterCount::kRateLimited);
    w.rejected_invalid = slot.count(comms::WriterCount::kInvalid);
    w.rejected_sequence = slot.count(comms::WriterCount::kSequence);
    w.commands_refused = slot.count(comms::WriterCount::kCommandRefused);
  }
  m.untracked_writer_rejections = gate.writers().untracked();
}

void DdsComms::Impl::maybePublishStatus(std::int64_t now_ns) noexcept {
  const comms::SetpointCounters& sp = gate.setpoints();
  const Significant significant{
      snapshot.state, snapshot.fault, snapshot.fault_joint,     snapshot.last_command_sequence,
      results.total,  gate.owner(),   snapshot.referenced_mask,
  };
  const CounterChange counters{
      sp.received.load(std::memory_order_relaxed),
      sp.rejected.load(std::memory_order_relaxed),
      commands_rejected.load(std::memory_order_relaxed) + gate.commandsRateLimited(),
  };
  const bool changed = !(significant == last_significant);
  const bool counted = !(counters == last_counters);
  const std::int64_t since_ns = now_ns - last_status_ns;
  if (status_published_once && !changed && since_ns < status_period_ns &&
      (!counted || since_ns < kCounterStatusIntervalNs)) {
    return;
  }
  skillsynth_proto_ControllerStatus& m = status_msg;
  m.publication = statuses_published.load(std::memory_order_relaxed) + 1;
  m.stamp_ns = now_ns;
  m.cycles = snapshot.cycles;
  m.safety_state = static_cast<std::uint8_t>(snapshot.state);
  wire::copyText(m.safety_state_text, toString(snapshot.state));
  m.fault_code = static_cast<std::uint8_t>(snapshot.fault);
  wire::copyText(m.fault_text, toString(snapshot.fault));
  m.fault_joint = snapshot.fault_joint;
  m.overruns = snapshot.overruns;
  m.setpoint_age_ns = snapshot.setpoint_age_ns;
  m.setpoints_received = counters.received;
  m.setpoints_applied = snapshot.setpoints_applied;
  m.setpoints_rejected = counters.rejected;
  m.rejected_non_finite = sp.non_finite.load(std::memory_order_relaxed);
  m.rejected_joint_count = sp.joint_count.load(std::memory_order_relaxed);
  m.rejected_limit = sp.limit.load(std::memory_order_relaxed);
  m.rejected_sequence = sp.sequence.load(std::memory_order_relaxed);
  m.rejected_other = sp.other.load(std::memory_order_relaxed);
  m.rejected_not_owner = sp.not_owner.load(std::memory_order_relaxed);
  m.rejected_rate_limited = sp.rate_limited.load(std::memory_order_relaxed);
  m.setpoints_accepted = sp.accepted.load(std::memory_order_relaxed);
  m.setpoints_superseded = setpoints_superseded.load(std::memory_order_relaxed);
  wire::copyText(m.last_rejection, comms::rejectionText(sp.last.load(std::memory_order_relaxed)));
  dds_requested_deadline_missed_status_t deadline{};
  if (dds_get_requested_deadline_missed_status(setpoint_reader.get(), &deadline) >= 0) {
    m.setpoint_deadline_missed += deadline.total_count_change;
  }
  m.last_command_sequence = snapshot.last_command_sequence;
  m.last_command_received_ns = last_command_received_ns;
  m.commands_rejected = counters.commands_rejected;
  m.commands_rate_limited = gate.commandsRateLimited();
  m.stream_owner_changes = gate.ownerChanges();
  for (std::size_t k = 0; k < skillsynth_proto_COMMAND_RESULTS; ++k) {
    skillsynth_proto_CommandResult& r = m.command_results[k];
    r = skillsynth_proto_CommandResult{};
    if (k >= results.total || k >= CommandOutcomeLog::kCapacity) {
      continue;
    }
    const CommandOutcome& o = results.at(results.total - 1 - k);  // newest first
    r.sequence_number = o.sequence;
    r.kind = o.kind;
    r.result = o.accepted() ? skillsynth_proto_COMMAND_ACCEPTED : skillsynth_proto_COMMAND_REFUSED;
    r.safety_state = static_cast<std::uint8_t>(o.state);
    wire::copyText(r.reason, toString(o.refusal));
  }
  fillWriters(m);
  m.secure = participant->secure();
  m.state_samples_dropped = snapshot.state_samples_dropped;
  copyLatency(snapshot.wakeup, m.wakeup);
  copyLatency(snapshot.compute, m.compute);
  m.referenced_mask = snapshot.referenced_mask;
  m.homing_mask = snapshot.homing_mask;
  for (std::size_t i = 0; i < hal::kMaxJoints; ++i) {
    m.homing_phase[i] = snapshot.homing_phase[i];
    m.reference_offset_rad[i] = snapshot.reference_offset_rad[i];
  }
  if (dds_write(status_writer.get(), &m) >= 0) {
    statuses_published.fetch_add(1, std::memory_order_relaxed);
  }
  last_significant = significant;
  last_counters = counters;
  status_published_once = true;
  last_status_ns = now_ns;
}

DdsComms::DdsComms(ControllerChannels& channels, const hal::RobotConfig& config,
                   const DdsCommsOptions& options)
    : impl_(std::make_unique<Impl>(channels, config, options)) {}

DdsComms::~DdsComms() {
  stop();
}

void DdsComms::start() {
  if (impl_->thread.joinable()) {
    return;
  }
  impl_->createEntities();
  if (impl_->options.receive_priority > 0) {
    impl_->receive_threads =
        comms::raiseReceiveThreads(impl_->options.receive_priority, 1'000'000'000);
  }
  impl_->stop_requested.store(false, std::memory_order_release);
  impl_->thread = std::thread([impl = impl_.get()] { impl->run(); });
  if (impl_->options.setpoint_take == SetpointTake::kThread) {
    impl_->setpoint_thread = std::thread([impl = impl_.get()] { impl->runSetpointThread(); });
  }
}

void DdsComms::stop() noexcept {
  if (impl_ == nullptr) {
    return;
  }
  if (impl_->thread.joinable()) {
    impl_->stop_requested.store(true, std::memory_order_release);
    (void)dds_set_guardcondition(impl_->guard.get(), true);
    impl_->thread.join();
  }
  if (impl_->setpoint_thread.joinable()) {
    impl_->stop_requested.store(true, std::memory_order_release);
    (void)dds_set_guardcondition(impl_->setpoint_guard.get(), true);
    impl_->setpoint_thread.join();
  }
  // The readers first: their deletion waits for a listener call in progress.
  impl_->retiring_reader.reset();
  impl_->setpoint_reader.reset();
  impl_->setpoint_guard.reset();
  impl_->setpoint_waitset.reset();
  // Children first (a participant's deletion would delete them anyway, but
  // then their handles would dangle in the Entity objects).
  impl_->guard.reset();
  impl_->waitset.reset();
  impl_->status_writer.reset();
  impl_->state_writer.reset();
  impl_->command_reader.reset();
  impl_->setpoint_reader.reset();
  impl_->participant.reset();
}

bool DdsComms::secure() const noexcept {
  return impl_->participant && impl_->participant->secure();
}

int DdsComms::receiveThreadsRaised() const noexcept {
  return impl_->receive_threads.raised;
}

const std::string& DdsComms::receiveThreadsError() const noexcept {
  return impl_->receive_threads.error;
}

DdsCommsCounters DdsComms::counters() const noexcept {
  DdsCommsCounters c;
  const comms::SetpointCounters& sp = impl_->gate.setpoints();
  c.setpoints_received = sp.received.load(std::memory_order_relaxed);
  c.setpoints_accepted = sp.accepted.load(std::memory_order_relaxed);
  c.setpoints_rejected = sp.rejected.load(std::memory_order_relaxed);
  c.setpoints_superseded = impl_->setpoints_superseded.load(std::memory_order_relaxed);
  c.commands_received = impl_->commands_received.load(std::memory_order_relaxed);
  c.commands_rejected = impl_->commands_rejected.load(std::memory_order_relaxed);
  c.states_published = impl_->states_published.load(std::memory_order_relaxed);
  c.statuses_published = impl_->statuses_published.load(std::memory_order_relaxed);
  return c;
}

}  // namespace skillsynth::rt
