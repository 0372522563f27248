#pragma once
// ControllerStatus for people (a few lines) and for scripts (JSON, SI units
// unless the key says otherwise). Non-RT.

#include <nlohmann/json.hpp>
#include <string>

#include "skillsynth/host/dds/endpoints.hpp"

namespace skillsynth::host::dds {

/// Multi-line human-readable summary.
[[nodiscard]] std::string statusToText(const Status& status);

/// One JSON object with every field (latencies keep their `_us` keys).
[[nodiscard]] nlohmann::json statusToJson(const Status& status);

/// Joint names the controller announced (actuator order).
[[nodiscard]] std::vector<std::string> jointNamesOf(const Status& status);

}  // namespace skillsynth::host::dds
