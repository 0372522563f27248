#pragma once
// What the host tools do with a controller over DDS: wait for its status,
// send an operator command and wait for its acknowledgement. Non-RT.

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "skillsynth/host/dds/endpoints.hpp"

namespace skillsynth::host::dds {

/// Wire value of a command name ("enable", "disable", "hold", "estop",
/// "reset"); nullopt for anything else.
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

/// Result of sendCommand.
struct CommandResult {
  bool delivered = false;     ///< a command reader (controller) matched and the sample was written
  bool acknowledged = false;  ///< a status echoed the sequence number
  std::uint64_t sequence = 0;
  std::optional<Status> status;  ///< the acknowledging status (or the last seen)
};

/// Sends `kind` to `robot` ("" any) with a fresh sequence number (CLOCK_MONOTONIC
/// ns, so it grows across processes on one machine) and waits up to `timeout`
/// in total for a controller to match and acknowledge it in its status.
[[nodiscard]] CommandResult sendCommand(const Domain& domain, const std::string& robot,
                                        std::uint8_t kind, std::chrono::milliseconds timeout);

}  // namespace skillsynth::host::dds
