// DdsComms: commands judged and forwarded to the loop, and the loop's
// verdicts on them (and its enables) followed back.

#include "dds_comms_impl.hpp"
#include "skillsynth/base/monotonic_clock.hpp"
#include "wire.hpp"

namespace skillsynth::rt {

using base::monotonicNs;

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

}  // namespace skillsynth::rt
