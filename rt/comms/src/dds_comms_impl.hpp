#pragma once
// DdsComms' state, shared by the files that implement it: dds_comms.cpp (the
// entities, the threads, the public API), dds_comms_setpoints.cpp (the take
// and the reader that follows the stream owner), dds_comms_commands.cpp (the
// commands and the loop's verdicts on them) and dds_comms_status.cpp
// (JointState and ControllerStatus). Private to rt/comms.

#include <dds/dds.h>

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "ingress_gate.hpp"
#include "receive_threads.hpp"
#include "skillsynth/proto/ControllerCommand.h"
#include "skillsynth/proto/ControllerStatus.h"
#include "skillsynth/proto/JointSetpoint.h"
#include "skillsynth/proto/JointState.h"
#include "skillsynth/proto/entity.hpp"
#include "skillsynth/proto/participant.hpp"
#include "skillsynth/rt/comms/dds_comms.hpp"
#include "skillsynth/rt/setpoint_validator.hpp"
#include "writer_table.hpp"

namespace skillsynth::rt {

struct DdsComms::Impl {
  /// Samples taken per dds_take call; deserialised into these fixed buffers.
  static constexpr std::size_t kTakeBatch = 8;
  /// dds_take calls per reader per wake-up: the comms thread's work per wake-up
  /// is bounded whatever arrives (the topic filters bound it per writer), so
  /// it always gets back to the state ring and the status.
  static constexpr std::size_t kTakesPerWake = 2;
  /// Counter-only status changes (rejections, receptions) publish at most this
  /// often: a flood must not turn into a status flood.
  static constexpr std::int64_t kCounterStatusIntervalNs = 20'000'000;
  /// Accepted setpoints remembered to stamp JointState.setpoint_received_ns.
  static constexpr std::size_t kReceivedHistory = 64;
  /// A reader being replaced is kept at most this long after its successor
  /// exists, waiting for the successor to deliver the stream of the writer it
  /// serves (a silent writer must not keep two readers).
  static constexpr std::int64_t kReaderHandoverNs = 3'000'000'000;
  /// And at least this long after the successor delivered the writer's first
  /// sample: the time the writer's side of the match may still take. Measured
  /// under stress-ng --cpu 2 (45 hand-overs): the host's writer matched the new
  /// reader up to 92 ms after the new reader had delivered its first sample.
  /// A writer silent through the old reader this long after the successor
  /// exists has no stream to lose: the old reader goes then.
  static constexpr std::int64_t kWriterMatchAllowanceNs = 1'000'000'000;
  /// After the old reader is gone, copies of samples it stored may still be on
  /// their way to the remaining reader (a delivering thread preempted between
  /// the two): the gate goes on recognising them this long.
  static constexpr std::int64_t kDuplicateGraceNs = 1'000'000'000;
  /// Tries to learn the partition of a new owner's writer (one per wake-up).
  static constexpr int kPartitionLookups = 50;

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
  static constexpr std::size_t kForwardedHistory = 32;

  /// Throws std::invalid_argument on options or a robot name the wire cannot carry.
  Impl(ControllerChannels& ch, const hal::RobotConfig& config, const DdsCommsOptions& opts);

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
  proto::Entity setpoint_reader;
  proto::Entity command_reader;
  // followOwner's (comms thread only).
  dds_entity_t setpoint_topic = 0;
  bool narrowing = false;          // secure, with per-host partitions, listener take
  std::string reader_partition;    // setpoint_reader's partition
  std::uint64_t narrowed_for = 0;  // the owner setpoint_reader was chosen for
  int partition_lookups = 0;       // tries for the current owner's partition
  proto::Entity retiring_reader;   // the previous reader, until handed over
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
  proto::Entity state_writer;
  proto::Entity status_writer;
  proto::Entity waitset;
  proto::Entity guard;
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
  proto::Entity setpoint_waitset;
  proto::Entity setpoint_guard;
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

}  // namespace skillsynth::rt
