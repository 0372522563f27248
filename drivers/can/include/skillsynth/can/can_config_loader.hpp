#pragma once
// Reads the `can:` section of a robot description (the hal loader accepts the
// key and leaves it here). Non-RT, start-up only.

#include <filesystem>
#include <string>
#include <string_view>

#include "skillsynth/can/can_config.hpp"
#include "skillsynth/hal/config_error.hpp"
#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::can {

/// The `can:` section of `path`, checked against `robot` (every actuator has
/// exactly one drive, node ids unique per bus, buses exist, ...) and against
/// the bus-load limit (bus_load_report.hpp).
/// @throws hal::ConfigError `file:line: can.field: problem`; a file without a
///         `can:` section is an error naming it.
[[nodiscard]] CanConfig loadCanConfig(const std::filesystem::path& path,
                                      const hal::RobotConfig& robot);
[[nodiscard]] CanConfig loadCanConfigFromString(std::string_view text, const std::string& name,
                                                const hal::RobotConfig& robot);

}  // namespace skillsynth::can
