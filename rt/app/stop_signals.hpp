#pragma once
// SIGINT and SIGTERM end a run. They are blocked process-wide before any
// thread exists (threads inherit the mask), so none can land in the RT thread
// or in a DDS thread; only the main thread takes them, synchronously.

#include <chrono>

namespace skillsynth::rt::app {

/// Blocks SIGINT and SIGTERM in the calling thread; call before the first
/// thread is spawned. Throws std::runtime_error naming pthread_sigmask.
void blockStopSignals();

/// Waits up to `timeout` for SIGINT/SIGTERM; returns the signal or 0.
int waitForStopSignal(std::chrono::milliseconds timeout);

}  // namespace skillsynth::rt::app
