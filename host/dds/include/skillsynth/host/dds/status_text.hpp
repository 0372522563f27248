#pragma once
// ControllerStatus for people (a few lines) and for scripts (JSON, SI units
// unless the key says otherwise). Non-RT.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "skillsynth/host/dds/endpoints.hpp"

namespace skillsynth::host::dds {

/// Multi-line human-readable summary.
[[nodiscard]] std::string statusToText(const Status& status);

/// One JSON object with every field (latencies keep their `_us` keys).
[[nodiscard]] nlohmann::json statusToJson(const Status& status);

/// A GUID as 32 hex digits ("" for all zero: none).
[[nodiscard]] std::string guidText(const std::uint8_t (&guid)[16]);

/// One command result as JSON: sequence, command, result, reason, state.
[[nodiscard]] nlohmann::json commandResultToJson(const skillsynth_proto_CommandResult& r);

/// Joint names the controller announced (actuator order).
[[nodiscard]] std::vector<std::string> jointNamesOf(const Status& status);

/// "DISABLED", "HOMING", ... of a safety_state octet.
[[nodiscard]] const char* stateName(std::uint8_t state);
/// "search", "done", ... of a ControllerStatus.homing_phase entry.
[[nodiscard]] const char* homingPhaseName(std::uint8_t phase);
/// Actuator `joint` is referenced (homed, or known at start).
[[nodiscard]] bool jointReferenced(const Status& status, std::uint32_t joint) noexcept;
/// Every actuator is referenced: enable may be accepted.
[[nodiscard]] bool allReferenced(const Status& status) noexcept;

}  // namespace skillsynth::host::dds
