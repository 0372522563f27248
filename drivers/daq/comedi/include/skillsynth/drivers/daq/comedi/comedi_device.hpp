#pragma once
// DaqDevice over comedilib: a real board, or the kernel's comedi_test driver.

#include <memory>
#include <string>

#include "skillsynth/drivers/daq/daq_device.hpp"

namespace skillsynth::drivers::daq {

/// Opens `path` (e.g. /dev/comedi0) with comedi_open. Non-RT.
/// @throws std::runtime_error naming the path and comedilib's reason.
[[nodiscard]] std::unique_ptr<DaqDevice> openComediDevice(const std::string& path);

}  // namespace skillsynth::drivers::daq
