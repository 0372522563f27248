#pragma once
// skillsynth-rt's run: the description loaded, the HAL, the controller and
// the cyclic executive built, the process set up for real time, the loop run
// on its source (DDS or the built-in reference) until --duration or a stop
// signal, the way out through SafeStop, the report printed and written.

#include "rt_arguments.hpp"

namespace skillsynth::rt::app {

/// Returns the exit status (main.cpp's header). SIGINT and SIGTERM must be
/// blocked already (blockStopSignals), before any thread exists.
int runController(const RtArguments& args);

}  // namespace skillsynth::rt::app
