#pragma once
// What the host tools do with a controller over DDS: wait for its status or
// its joint state, send an operator command and wait for its
// acknowledgement. Non-RT.

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "skillsynth/host/dds/endpoints.hpp"

namespace skillsynth::host::dds {

/// Wire value of a command name ("enable", "disable", "hold", "estop",
/// "reset", "home"); nullopt for anything else.
[[nodiscard]] std::optional<std::uint8_t> commandKindFromName(std::string_view name);
[[nodiscard]] std::string_view commandName(std::uint8_t kind) noexcept;

/// The robot id of a sample as a string.
[[nodiscard]] std::string robotIdOf(const char* wire_id);

/// Waits for a status from `robot` ("" any) that satisfies `accept` (every
/// status when empty); nullopt on timeout. Statuses from other robots and
/// those not accepted are skipped.
[[nodiscard]] std::optional<Status> waitForStatus(
    Reader<Status>& reader, const std::string& robot, std::chrono::nanoseconds timeout,
    const std::function<bool(const Status&)>& accept = {});

/// Waits for a joint state from `robot` ("" any): the newest that has
/// arrived, or the first within `timeout`; nullopt on timeout. States from
/// other robots on the domain are skipped.
[[nodiscard]] std::optional<State> waitForState(Reader<State>& reader, const std::string& robot,
                                                std::chrono::nanoseconds timeout);

/// The result of command `sequence` in `status`'s command_results; nullopt
/// when the status does not (or no longer) list it.
[[nodiscard]] std::optional<skillsynth_proto_CommandResult> findCommandResult(
    const Status& status, std::uint64_t sequence) noexcept;

/// Result of sendCommand.
struct CommandResult {
  bool delivered = false;     ///< a command reader (controller) matched and the sample was written
  bool acknowledged = false;  ///< a status reported the command's result
  bool accepted = false;      ///< ... and it was accepted
  std::string reason;         ///< why it was refused ("" when accepted or not acknowledged)
  std::uint8_t judged_in_state = 0;  ///< the controller's safety state when it judged it
  std::uint64_t sequence = 0;
  std::int64_t valid_until_ns = 0;  ///< the lifespan sent, in the controller's clock (0 none)
  std::optional<Status> status;     ///< the acknowledging status (or the last seen)
};

/// Default lifespan of a command: long enough for a loaded machine, short
/// enough that a retransmission cannot act seconds late.
inline constexpr std::chrono::milliseconds kDefaultCommandLifespan{1000};

/// Sends `kind` to `robot` ("" any; the controller refuses it for enable and
/// reset) with a fresh sequence number (CLOCK_MONOTONIC ns, so it grows
/// across processes on one machine) and a lifespan: valid_until_ns is the
/// controller's clock taken from a status it published, plus the time since
/// this host received that status, plus `lifespan` (an estimate that errs
/// early, never late). Waits up to `timeout` in total for a controller to
/// match and report the command's result in its status. `joint_mask`: the
/// joints of a home command (bit i = actuator i; 0 all).
[[nodiscard]] CommandResult sendCommand(
    const Domain& domain, const std::string& robot, std::uint8_t kind,
    std::chrono::milliseconds timeout, std::chrono::milliseconds lifespan = kDefaultCommandLifespan,
    std::uint32_t joint_mask = 0);

}  // namespace skillsynth::host::dds
