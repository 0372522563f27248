#pragma once
// SIGINT/SIGTERM for the streaming tools (play, monitor, record): the handler
// only sets a flag, the tool's loop polls it and stops cleanly. Non-RT.

namespace skillsynth::host::dds {

/// Installs the handler for SIGINT and SIGTERM (idempotent).
void installInterruptHandler();

/// True once SIGINT or SIGTERM arrived.
[[nodiscard]] bool interrupted() noexcept;

}  // namespace skillsynth::host::dds
