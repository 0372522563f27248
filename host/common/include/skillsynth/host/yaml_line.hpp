#pragma once
// The line of a YAML position as locate() takes it: 1-based, 0 when unknown
// (locate then names the file alone). yaml-cpp counts lines from 0 in an int
// and marks an unknown position with -1, so the +1 is done after widening.

#include <yaml-cpp/mark.h>
#include <yaml-cpp/node/node.h>

#include <cstddef>

namespace skillsynth::host {

[[nodiscard]] inline std::size_t yamlLine(const YAML::Mark& mark) noexcept {
  return mark.is_null() || mark.line < 0 ? 0 : static_cast<std::size_t>(mark.line) + 1;
}

/// 0 for a node that is not in the file (a missing key).
[[nodiscard]] inline std::size_t yamlLine(const YAML::Node& node) {
  return node.IsDefined() ? yamlLine(node.Mark()) : 0;
}

}  // namespace skillsynth::host
