#pragma once
// Wait-free single-writer/single-reader mailbox holding the latest value.
// The writer never waits for the reader and vice versa; the reader always gets
// the most recent complete value. Used for setpoints (comms -> RT) and status
// (RT -> comms). Latest wins: a value written before the reader took the one
// before it replaces that one, and write() says so, so the writer can count
// what the reader never saw.

#include <atomic>
#include <cstdint>
#include <type_traits>

namespace skillsynth::rt {

template <typename T>
class TripleBuffer {
  static_assert(std::is_trivially_copyable_v<T>, "the RT side copies values, never allocates");

 public:
  /// Writer thread only. Copies `value` into the back slot and publishes it.
  /// True when it superseded a published value the reader had not taken
  /// (that value is never read); exact, since the flag and the slot swap in
  /// one atomic exchange.
  bool write(const T& value) noexcept {
    slots_[back_] = value;
    // Swap the back slot with the middle one and mark it fresh; acq_rel
    // publishes our write and takes the slot the reader released.
    const std::uint8_t prev =
        middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = prev & kIndexMask;
    return (prev & kFresh) != 0;
  }

  /// Reader thread only. Returns true and copies the latest value into `out`
  /// when a value newer than the last read was published; false otherwise
  /// (`out` untouched).
  [[nodiscard]] bool read(T& out) noexcept {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) {
      return false;
    }
    const std::uint8_t prev = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = prev & kIndexMask;
    out = slots_[front_];
    return true;
  }

 private:
  static constexpr std::uint8_t kFresh = 0x4;
  static constexpr std::uint8_t kIndexMask = 0x3;

  T slots_[3]{};
  alignas(64) std::atomic<std::uint8_t> middle_{1};
  alignas(64) std::uint8_t back_ = 0;   // writer's
  alignas(64) std::uint8_t front_ = 2;  // reader's
};

}  // namespace skillsynth::rt
