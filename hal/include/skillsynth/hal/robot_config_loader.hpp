#pragma once
// Loads and validates a robot description (config/*.yaml) into hal::RobotConfig.
// Non-RT: call at start-up; the result is then copied into fixed-size arrays.

#include <filesystem>
#include <string>
#include <string_view>

#include "skillsynth/hal/config_error.hpp"
#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::hal {

/// Reads `path` and returns the validated robot description, with
/// `source_file` set to `path`.
///
/// Every field is checked for type, finiteness and range, cross-field rules
/// hold (limits ordered, couplings reference existing actuators and joints,
/// every actuator is a joint, unique names, ...), and unknown keys are errors
/// so that a typo cannot silently fall back to a default. The `kinematics:`
/// section is skipped (the host kinematics code reads it), and so is `daq:`
/// (drivers/daq/daq_config_loader.hpp reads it). `actuator_defaults:`
/// is merged key by key under every entry of `actuators:`.
///
/// @throws ConfigError `file:line: field: problem` for the first problem found,
///         including a missing/unreadable file and YAML syntax errors.
[[nodiscard]] RobotConfig loadRobotConfig(const std::filesystem::path& path);

/// Same as loadRobotConfig, from YAML text; `name_for_messages` stands for the
/// file name in error messages and becomes `source_file`.
[[nodiscard]] RobotConfig loadRobotConfigFromString(std::string_view text,
                                                    const std::string& name_for_messages);

}  // namespace skillsynth::hal
