#pragma once
// skillsynth-rt --check-config: the robot description and, when it has one,
// its CAN set-up with each bus's worst-case load; nothing is opened.

#include "rt_arguments.hpp"

namespace skillsynth::rt::app {

/// Prints the checks on stderr (and one JSON object on stdout with --json).
/// Returns 0, or kExitBadInput naming the field of a bad description.
int runCheckConfig(const RtArguments& args);

}  // namespace skillsynth::rt::app
