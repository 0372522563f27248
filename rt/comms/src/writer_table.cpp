#include "writer_table.hpp"

namespace skillsynth::rt::comms {

WriterSlot* WriterTable::slotFor(std::uint64_t handle, WriterTopic topic) noexcept {
  for (WriterSlot& slot : slots_) {
    std::uint64_t h = slot.handle.load(std::memory_order_acquire);
    if (h == handle) {
      return &slot;
    }
    if (h == 0) {
      // A free slot: claim it, unless another thread claimed it first (for
      // this writer or another one).
      if (slot.handle.compare_exchange_strong(h, handle, std::memory_order_acq_rel)) {
        slot.topic.store(static_cast<std::uint8_t>(topic), std::memory_order_relaxed);
        return &slot;
      }
      if (h == handle) {
        return &slot;
      }
    }
  }
  wanted_.store(true, std::memory_order_relaxed);
  return nullptr;
}

void WriterTable::release(std::size_t i) noexcept {
  WriterSlot& slot = slots_[i];
  for (auto& c : slot.counts) {
    c.store(0, std::memory_order_relaxed);
  }
  slot.handle.store(0, std::memory_order_release);
}

void WriterTable::count(WriterSlot* slot, WriterCount what) noexcept {
  if (slot != nullptr) {
    slot->counts[static_cast<std::size_t>(what)].fetch_add(1, std::memory_order_relaxed);
  } else if (what != WriterCount::kAccepted) {
    untracked_.fetch_add(1, std::memory_order_relaxed);
  }
}

}  // namespace skillsynth::rt::comms
