#pragma once
// Last-gasp safe output: a D/A converter holds its last value when the
// process dies, so on a fatal signal (SIGSEGV, SIGBUS, SIGFPE, SIGILL,
// SIGABRT, and SIGTERM/SIGINT/SIGHUP/SIGQUIT where nobody else handles them)
// the handler runs every registered board's prebuilt safe list - one ioctl
// each, async-signal-safe - and then lets the signal kill the process as it
// would have. It cannot help against SIGKILL, a kernel hang or a power loss:
// that is the external watchdog relay's job (drivers/daq/README.md).

#include <comedi.h>

#include "skillsynth/drivers/daq/daq_device.hpp"

namespace skillsynth::drivers::daq {

/// Registers `list` to be run on `device` by the fatal-signal handler, and
/// installs the handler on first use. Both must outlive the registration.
/// Non-RT. Returns false when every slot is taken (then nothing is guarded).
[[nodiscard]] bool registerSafeOutput(DaqDevice& device, comedi_insnlist& list) noexcept;

/// Removes a registration (before the device closes). Non-RT.
void unregisterSafeOutput(const DaqDevice& device) noexcept;

}  // namespace skillsynth::drivers::daq
