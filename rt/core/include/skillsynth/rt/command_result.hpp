#pragma once
// What became of one operator command: accepted, or refused and why. The RT
// thread judges a command against the supervisor's state; the comms thread
// refuses it before it reaches the loop when it is malformed, addressed to
// every robot where it must name one, or past its lifespan. Both report the
// result in ControllerStatus.command_results (proto/README.md). The numeric
// values of CommandRefusal are not on the wire (its text is): append freely.

#include <array>
#include <cstdint>
#include <string_view>

#include "skillsynth/rt/safety_state.hpp"

namespace skillsynth::rt {

enum class CommandRefusal : std::uint8_t {
  kNone = 0,                ///< accepted
  kNotAllowedInState = 1,   ///< the supervisor refuses it in its current state
  kExpired = 2,             ///< arrived after its valid_until (a late retransmission)
  kNoLifespan = 3,          ///< carries no valid_until (only estop may)
  kLifespanTooLong = 4,     ///< valid_until further ahead than the allowed lifespan
  kRobotIdRequired = 5,     ///< enable/reset addressed to every robot ("")
  kUnknownKind = 6,         ///< not a CommandKind value
  kBadSequence = 7,         ///< sequence number 0
  kQueueFull = 8,           ///< the command ring to the loop was full
  kPositionUnknown = 9,     ///< enable while a joint's angle is unknown (after an outage)
  kNotReferenced = 10,      ///< enable while a joint has not been homed yet
  kOffsetImplausible = 11,  ///< enable while a stored offset put a joint outside its window
};

[[nodiscard]] constexpr std::string_view toString(CommandRefusal r) noexcept {
  switch (r) {
    case CommandRefusal::kNone:
      return "";
    case CommandRefusal::kNotAllowedInState:
      return "not_allowed_in_state";
    case CommandRefusal::kExpired:
      return "expired";
    case CommandRefusal::kNoLifespan:
      return "no_lifespan";
    case CommandRefusal::kLifespanTooLong:
      return "lifespan_too_long";
    case CommandRefusal::kRobotIdRequired:
      return "robot_id_required";
    case CommandRefusal::kUnknownKind:
      return "unknown_kind";
    case CommandRefusal::kBadSequence:
      return "bad_sequence";
    case CommandRefusal::kQueueFull:
      return "queue_full";
    case CommandRefusal::kPositionUnknown:
      return "position_unknown";
    case CommandRefusal::kNotReferenced:
      return "not_referenced";
    case CommandRefusal::kOffsetImplausible:
      return "offset_implausible";
  }
  return "unknown";
}

/// One command's result. `kind` is the wire octet, so an unknown kind can be
/// reported as received.
struct CommandOutcome {
  std::uint64_t sequence = 0;  ///< 0: empty
  std::uint8_t kind = 0;
  CommandRefusal refusal = CommandRefusal::kNone;
  SafetyState state = SafetyState::kInit;  ///< the state the command was judged in
  [[nodiscard]] bool accepted() const noexcept { return refusal == CommandRefusal::kNone; }
};

/// The last kCapacity outcomes and how many were ever recorded, so a reader
/// that copies it now and then can tell which ones are new. Fixed size; one
/// writer thread.
struct CommandOutcomeLog {
  static constexpr std::size_t kCapacity = 8;
  std::array<CommandOutcome, kCapacity> entries{};
  std::uint64_t total = 0;  ///< outcomes ever recorded; entry i is at i % kCapacity

  void record(const CommandOutcome& outcome) noexcept {
    entries[total % kCapacity] = outcome;
    ++total;
  }
  /// The outcome recorded as number `index` (valid for total - kCapacity <= index < total).
  [[nodiscard]] const CommandOutcome& at(std::uint64_t index) const noexcept {
    return entries[index % kCapacity];
  }
};

}  // namespace skillsynth::rt
