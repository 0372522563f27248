// DdsComms: setpoints taken into the loop's mailbox, and the secure
// controller's setpoint reader following the stream owner (followOwner).

#include <cstdio>

#include "dds_comms_impl.hpp"
#include "skillsynth/base/monotonic_clock.hpp"
#include "skillsynth/proto/setpoint_partition.hpp"
#include "wire.hpp"

namespace skillsynth::rt {

using base::monotonicNs;
using proto::Entity;

namespace {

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

}  // namespace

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

}  // namespace skillsynth::rt
