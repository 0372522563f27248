#pragma once
// SIGINT/SIGTERM for the streaming tools (play, monitor, record): the handler
// only sets a flag, the tool's loop polls it and stops cleanly. Non-RT.

#include <cstdint>

namespace skillsynth::host::dds {

/// Installs the handler for SIGINT and SIGTERM (idempotent).
void installInterruptHandler();

/// True once SIGINT or SIGTERM arrived.
[[nodiscard]] bool interrupted() noexcept;

/// Sleeps until CLOCK_MONOTONIC reads `t_ns`, or returns once SIGINT or
/// SIGTERM arrived: the handler's EINTR ends the sleep of a tool pacing its
/// stream, which then sees interrupted() and stops.
void sleepUntilUnlessInterrupted(std::int64_t t_ns);

}  // namespace skillsynth::host::dds
