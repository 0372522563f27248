#pragma once
// What may enter the comms thread from DDS, decided as early as possible.
//
// Two stages. The topic filters (admitSetpoint, admitCommand) run on
// Cyclone's delivery threads before a sample is stored in a reader's history,
// so a sample they refuse never wakes the comms thread and never replaces the
// owner's newest setpoint in the KEEP_LAST 1 history: a flood from another
// writer costs the comms thread nothing. They check the robot id, the stream
// owner, a per-writer rate limit and (setpoints) the validator's checks that
// need no history. The comms thread then takes what passed (takeSetpoint):
// the owner again (a sample may have passed the filter just before the owner
// was latched), the sequence, and latches the owner.
//
// Stream ownership: the writer (publication handle) of the first setpoint
// accepted after start-up or after an accepted enable owns the stream until
// the next accepted enable; samples of every other writer are rejected
// (not_owner). openStream() forgets the owner and the last sequence, so a host
// whose sequences start lower (a reboot, another machine) can take over
// through disable/enable. See proto/README.md for why this and not DDS
// exclusive ownership.
//
// Counters are per reason and per writer (WriterTable). Any thread may call
// the const accessors; openStream and takeSetpoint are comms thread only.

#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <string_view>

#include "rate_limiter.hpp"
#include "skillsynth/proto/ControllerCommand.h"
#include "skillsynth/proto/JointSetpoint.h"
#include "skillsynth/rt/controller_channels.hpp"
#include "skillsynth/rt/setpoint_validator.hpp"
#include "writer_table.hpp"

namespace skillsynth::rt::comms {

/// Why a setpoint was rejected beyond the validator's verdicts.
enum class StreamRejection : std::uint8_t {
  kNone = 0,
  kVerdict = 1,      ///< see the SetpointVerdict
  kNotOwner = 2,     ///< another writer owns the stream
  kRateLimited = 3,  ///< over the writer's setpoint rate
};

struct IngressRates {
  RateLimit setpoint = RateLimit::of(1000.0, 32);  ///< per writer: a 500 Hz stream fits twice
  RateLimit command = RateLimit::of(20.0, 10);     ///< per writer: an operator, not a script loop
};

/// Setpoint counters by reason; any thread reads them.
struct SetpointCounters {
  std::atomic<std::uint64_t> received{0};  ///< addressed to this robot, seen by the filter
  std::atomic<std::uint64_t> accepted{0};  ///< forwarded to the loop
  std::atomic<std::uint64_t> rejected{0};  ///< sum of the reasons below
  std::atomic<std::uint64_t> non_finite{0};
  std::atomic<std::uint64_t> joint_count{0};
  std::atomic<std::uint64_t> limit{0};
  std::atomic<std::uint64_t> sequence{0};
  std::atomic<std::uint64_t> other{0};  ///< unknown mode, ...
  std::atomic<std::uint64_t> not_owner{0};
  std::atomic<std::uint64_t> rate_limited{0};
  /// The last rejection: StreamRejection in the high byte, SetpointVerdict in the low.
  std::atomic<std::uint16_t> last{0};
};

/// Text of a packed SetpointCounters::last ("" none).
[[nodiscard]] std::string_view rejectionText(std::uint16_t last) noexcept;

class IngressGate {
 public:
  IngressGate(std::string robot, const SetpointLimits& limits, const IngressRates& rates);

  /// Topic filter of the setpoint reader (Cyclone's threads). True: store it.
  [[nodiscard]] bool admitSetpoint(const skillsynth_proto_JointSetpoint& sample,
                                   std::uint64_t writer, std::int64_t now_ns) noexcept;
  /// Topic filter of the command reader (Cyclone's threads). True: store it.
  [[nodiscard]] bool admitCommand(const skillsynth_proto_ControllerCommand& sample,
                                  std::uint64_t writer, std::int64_t now_ns) noexcept;

  /// The setpoint-taking thread (the comms thread, Cyclone's delivery thread
  /// in a listener, or the setpoint thread): the final decision on a
  /// setpoint that passed the filter, from `writer`. True: forward it to the
  /// loop (and `writer` owns the stream if nobody did). One thread at a time
  /// (two readers' listeners take under one mutex).
  [[nodiscard]] bool takeSetpoint(const Setpoint& setpoint, std::uint64_t writer) noexcept;

  /// Any one thread (the comms thread, which sees the loop's enables): an
  /// accepted enable; the next accepted stream owns, from any sequence. The
  /// sequence is forgotten by the taking thread at its next take.
  void openStream() noexcept;

  /// The comms thread, while two setpoint readers match the same writers (a
  /// secure controller moving its reader between the open and the owner's
  /// partition), and for a while after (a copy may still be on its way to the
  /// remaining reader). Each sample then reaches both readers: the filter
  /// gives the second copy (same writer, same sequence as the sample the same
  /// delivering thread filtered just before) the first one's verdict without
  /// counting it again, so both readers store what passed; takeSetpoint drops
  /// a sample it already judged (same writer and sequence) without counting
  /// it, so the copy taken second is neither applied twice nor a stale
  /// sequence. Meanwhile an exact repeat from a host is dropped uncounted too.
  void setDuplicateReaders(bool on) noexcept {
    duplicate_readers_.store(on, std::memory_order_relaxed);
  }

  /// Publication handle of the owner; 0: open to the next stream.
  [[nodiscard]] std::uint64_t owner() const noexcept {
    return owner_.load(std::memory_order_acquire);
  }
  [[nodiscard]] std::uint32_t ownerChanges() const noexcept {
    return owner_changes_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] const SetpointCounters& setpoints() const noexcept { return counters_; }
  [[nodiscard]] std::uint64_t commandsRateLimited() const noexcept {
    return commands_rate_limited_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] WriterTable& writers() noexcept { return writers_; }
  [[nodiscard]] const WriterTable& writers() const noexcept { return writers_; }
  [[nodiscard]] bool addresses(const char* wire_id) const noexcept;

 private:
  void reject(WriterSlot* slot, StreamRejection why, SetpointVerdict verdict) noexcept;
  /// True when (writer, sequence) was judged among the last kJudgedHistory
  /// takes; records it otherwise. The taking thread only.
  [[nodiscard]] bool judgedBefore(std::uint64_t writer, std::uint64_t sequence) noexcept;

  /// Samples judged by takeSetpoint remembered to recognise the copy of one
  /// taken through the other reader. A copy waits in a KEEP_LAST
  /// SKILLSYNTH_SETPOINT_READER_DEPTH (8) history, and the filter keeps every
  /// writer but the owner out of both once it owns, so 32 covers the copies
  /// of four full histories.
  static constexpr std::size_t kJudgedHistory = 32;
  struct JudgedSample {
    std::uint64_t writer = 0;
    std::uint64_t sequence = 0;
  };

  const std::string robot_;
  const SetpointLimits limits_;
  const IngressRates rates_;
  WriterTable writers_;
  SetpointCounters counters_;
  std::atomic<std::uint64_t> commands_rate_limited_{0};
  std::atomic<std::uint64_t> owner_{0};
  std::atomic<std::uint32_t> owner_changes_{0};
  std::atomic<bool> reopened_{false};  // openStream -> the taking thread
  std::atomic<bool> duplicate_readers_{false};
  std::uint64_t last_sequence_ = 0;                    // the taking thread only
  std::array<JudgedSample, kJudgedHistory> judged_{};  // the taking thread only
  std::size_t judged_next_ = 0;                        // the taking thread only
};

}  // namespace skillsynth::rt::comms
