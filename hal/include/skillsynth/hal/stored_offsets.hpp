#pragma once
// The reference offsets of one robot, stored by `skillsynth home --save` and
// read by `skillsynth-rt --offsets` (docs/safety.md, Homing): what referencing
// adds to each joint's decoded angle, rad. Only joints with
// `homing.method: absolute` take theirs at start (an incremental counter's
// offset is lost at power-off); the controller checks each against the
// joint's plausibility window before it trusts it.
//
//   # written by skillsynth home --save
//   robot: ur5
//   offsets_rad:
//     shoulder_pan: 0.00123
//     wrist_3: -0.0004
//
// Non-RT (start-up and host tools).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::hal {

/// One offset per actuator of the robot, in actuator order; nullopt where
/// the file has none.
using StoredOffsets = std::vector<std::optional<double>>;

/// Reads `path` for `config`. Throws ConfigError (file:line: field: problem)
/// for a file that is not this robot's (its `robot:` differs), names a joint
/// the robot does not have, lists one twice, or holds a non-finite value.
[[nodiscard]] StoredOffsets loadStoredOffsets(const std::filesystem::path& path,
                                              const RobotConfig& config);
/// The same from text (`name_for_messages` stands for the file in errors).
[[nodiscard]] StoredOffsets loadStoredOffsetsFromString(const std::string& text,
                                                        const std::string& name_for_messages,
                                                        const RobotConfig& config);

/// The file's text for `robot`: one line per joint that has an offset
/// (`names[i]` and `offsets_rad[i]`, the same length), full double precision.
[[nodiscard]] std::string formatStoredOffsets(const std::string& robot,
                                              const std::vector<std::string>& names,
                                              const StoredOffsets& offsets_rad);

}  // namespace skillsynth::hal
