#pragma once
// Counters per DDS writer of setpoints and commands, in a small fixed table
// (ControllerStatus.writers): which host is rejected, for what, how often.
// Writers are keyed by the publication handle of their samples' info; a
// slot is claimed by the first sample of a new writer and kept for the life
// of the process (counters are cumulative). Past the table's capacity, a
// writer's rejections are counted in one shared "untracked" counter and its
// samples share one rate limit, and the table asks (wanted()) for the slots
// of writers that left to be released. Any thread (the topic filters run on
// Cyclone's delivery threads); lock-free, noexcept, no allocation.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "rate_limiter.hpp"

namespace skillsynth::rt::comms {

enum class WriterTopic : std::uint8_t {
  kSetpoint = 0,  ///< proto WRITER_TOPIC_SETPOINT
  kCommand = 1,   ///< proto WRITER_TOPIC_COMMAND
};

/// What a writer's sample was counted as.
enum class WriterCount : std::uint8_t {
  kAccepted = 0,
  kNotOwner = 1,
  kRateLimited = 2,
  kInvalid = 3,
  kSequence = 4,
  kCommandRefused = 5,
};
inline constexpr std::size_t kWriterCounts = 6;

struct WriterSlot {
  std::atomic<std::uint64_t> handle{0};  ///< publication handle; 0: free
  std::atomic<std::uint8_t> topic{0};    ///< WriterTopic
  std::array<std::atomic<std::uint64_t>, kWriterCounts> counts{};
  RateLimiter rate;

  [[nodiscard]] std::uint64_t count(WriterCount what) const noexcept {
    return counts[static_cast<std::size_t>(what)].load(std::memory_order_relaxed);
  }
};

class WriterTable {
 public:
  static constexpr std::size_t kCapacity = 8;  ///< = proto MAX_TRACKED_WRITERS

  /// The slot of writer `handle` (non-zero), claiming a free one for a new
  /// writer; nullptr when the table is full.
  [[nodiscard]] WriterSlot* slotFor(std::uint64_t handle, WriterTopic topic) noexcept;

  /// Counts `what` for the writer of `slot` (nullptr: an untracked writer,
  /// whose rejections go to untracked()).
  void count(WriterSlot* slot, WriterCount what) noexcept;

  /// The rate limiter of `slot`, or the one shared by untracked writers.
  [[nodiscard]] RateLimiter& limiterOf(WriterSlot* slot) noexcept {
    return slot != nullptr ? slot->rate : untracked_rate_;
  }

  [[nodiscard]] const WriterSlot& at(std::size_t i) const noexcept { return slots_[i]; }

  /// True when a writer found no free slot since the last clearWanted().
  [[nodiscard]] bool wanted() const noexcept { return wanted_.load(std::memory_order_relaxed); }
  void clearWanted() noexcept { wanted_.store(false, std::memory_order_relaxed); }
  /// Frees slot `i` (its writer left): counters to zero, then the handle, so
  /// a new writer starts from zero. A filter that still counts for the old
  /// writer at that moment may land one count in the new writer's slot.
  void release(std::size_t i) noexcept;
  [[nodiscard]] std::uint64_t untracked() const noexcept {
    return untracked_.load(std::memory_order_relaxed);
  }

 private:
  std::array<WriterSlot, kCapacity> slots_{};
  std::atomic<std::uint64_t> untracked_{0};
  std::atomic<bool> wanted_{false};
  RateLimiter untracked_rate_;
};

}  // namespace skillsynth::rt::comms
