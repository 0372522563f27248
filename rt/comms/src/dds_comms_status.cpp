// DdsComms: JointState published from the loop's state ring, and
// ControllerStatus on every significant change and at the status rate.

#include <cstring>

#include "dds_comms_impl.hpp"
#include "wire.hpp"

namespace skillsynth::rt {

namespace {

void copyGuid(const dds_guid_t& in, std::uint8_t (&out)[16]) noexcept {
  for (std::size_t i = 0; i < 16; ++i) {
    out[i] = in.v[i];
  }
}

void copyLatency(const LatencySummary& in, skillsynth_proto_LatencySummary& out) noexcept {
  out.p50_us = in.p50_us;
  out.p99_us = in.p99_us;
  out.max_us = in.max_us;
}

}  // namespace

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

}  // namespace skillsynth::rt
