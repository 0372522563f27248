#pragma once
// Reads the `daq:` section of a robot description: inline, or a file name
// (relative to the description) whose whole document is that section. The
// format is documented in drivers/daq/README.md and config/gifu_hand_daq.yaml.
// Non-RT: start-up only.

#include <filesystem>
#include <string>
#include <string_view>

#include "skillsynth/drivers/daq/daq_config.hpp"
#include "skillsynth/hal/config_error.hpp"
#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::drivers::daq {

/// The DAQ layout of `robot` (already loaded from `robot.source_file` by
/// hal::loadRobotConfig). Every actuator must appear exactly once in each of
/// `counters`, `adc` and `dac`; no two signals may share a channel; unknown
/// keys are errors.
/// @throws hal::ConfigError `file:line: field: problem`, also when the
///         description has no `daq:` section.
[[nodiscard]] DaqConfig loadDaqConfig(const hal::RobotConfig& robot);

/// The same from the text of a `daq:` section's document (the included file's
/// form: `devices:`, `counters:`, ... at the top level). `name_for_messages`
/// stands for the file name in messages.
[[nodiscard]] DaqConfig loadDaqConfigFromString(std::string_view text,
                                                const std::string& name_for_messages,
                                                const hal::RobotConfig& robot);

}  // namespace skillsynth::drivers::daq
