#pragma once
// `skillsynth play`: which file column feeds each setpoint entry. The
// controller takes setpoints in its actuator order; a file names its columns.
// Matching them by name is what keeps a stream from driving the wrong joints,
// so every mismatch is refused before the first sample, unless the user said
// how to resolve it (--file-order, --hold-missing).

#include <optional>
#include <string>
#include <vector>

namespace skillsynth::cli {

/// Where each setpoint entry comes from: a file column, or (-1) held at the
/// joint's position when streaming started.
struct ColumnPlan {
  std::vector<int> source;
  std::vector<std::string> held;  ///< names of the held joints
};

/// Setpoint entries in the controller's actuator order (`controller_joints`,
/// from its status), each from the file column of the same name. A file
/// column the controller lacks, or a controller joint the file lacks (unless
/// `hold_missing`), is bad input. With `file_order` the columns go as they
/// are, and only their count is checked against the controller's, when its
/// joints are known; without it `controller_joints` must be given. Throws
/// host::InputError naming `file` and the column or joint.
[[nodiscard]] ColumnPlan planColumns(
    const std::string& file, const std::vector<std::string>& file_joints,
    const std::optional<std::vector<std::string>>& controller_joints, bool file_order,
    bool hold_missing);

}  // namespace skillsynth::cli
