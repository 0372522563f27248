#include "play_column_plan.hpp"

#include <algorithm>

#include "skillsynth/host/input_error.hpp"

namespace skillsynth::cli {

ColumnPlan planColumns(const std::string& file, const std::vector<std::string>& file_joints,
                       const std::optional<std::vector<std::string>>& controller_joints,
                       bool file_order, bool hold_missing) {
  ColumnPlan plan;
  if (file_order) {
    const std::size_t want = controller_joints ? controller_joints->size() : file_joints.size();
    if (want != file_joints.size()) {
      throw host::InputError(
          host::locate(file, 0,
                       std::to_string(file_joints.size()) +
                           " joint columns for --file-order, the controller has " +
                           std::to_string(want) + " actuators"));
    }
    for (std::size_t i = 0; i < file_joints.size(); ++i) {
      plan.source.push_back(static_cast<int>(i));
    }
    return plan;
  }
  const std::vector<std::string>& names = controller_joints.value();
  for (std::size_t i = 0; i < file_joints.size(); ++i) {
    if (std::find(names.begin(), names.end(), file_joints[i]) == names.end()) {
      std::string list;
      for (const std::string& n : names) {
        list += (list.empty() ? "" : ", ") + n;
      }
      throw host::InputError(host::locate(file, 0,
                                          "column " + std::to_string(i + 2) + " ('" +
                                              file_joints[i] +
                                              "') is not a joint of the controller (" + list +
                                              "); --file-order sends the columns as they are"));
    }
  }
  std::vector<std::string> missing;
  for (const std::string& name : names) {
    const auto it = std::find(file_joints.begin(), file_joints.end(), name);
    if (it == file_joints.end()) {
      missing.push_back(name);
      plan.source.push_back(-1);
      plan.held.push_back(name);
    } else {
      plan.source.push_back(static_cast<int>(it - file_joints.begin()));
    }
  }
  if (!missing.empty() && !hold_missing) {
    throw host::InputError(host::locate(
        file, 0,
        "no column for controller joint '" + missing.front() + "'" +
            (missing.size() > 1 ? " (and " + std::to_string(missing.size() - 1) + " more)"
                                : std::string()) +
            "; --hold-missing holds the joints the file lacks where they are"));
  }
  return plan;
}

}  // namespace skillsynth::cli
