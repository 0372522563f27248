#pragma once
// What `skillsynth record` writes: the recording CSV (DESIGN.md format,
// `_rad` columns named after the controller's actuators) whose first comment
// says where it came from and how its samples were timed.

#include <string>
#include <vector>

#include "skillsynth/host/recording.hpp"

namespace skillsynth::cli {

/// The comment naming the robot, the signal (setpoint, reference or
/// measured) and the timing (`rate_hz` > 0: resampled onto k / rate).
[[nodiscard]] std::string recordComment(const std::string& robot, const std::string& signal,
                                        double rate_hz);

/// The recording of `names`' angles: `rows[i]` at `t_s[i]`, in rad.
[[nodiscard]] host::Recording recordingOf(const std::vector<std::string>& names,
                                          const std::vector<double>& t_s,
                                          const std::vector<std::vector<double>>& rows,
                                          const std::string& comment);

}  // namespace skillsynth::cli
