#pragma once
// TeleopStatus (proto/idl/TeleopStatus.idl): `skillsynth teleop`'s counters
// on DDS, for the operator console and scripts. Non-RT.

#include <cstdint>
#include <nlohmann/json.hpp>

#include "skillsynth/host/dds/endpoints.hpp"

namespace skillsynth::host::dds {

/// "waiting", "streaming", "done", "failed" of TeleopStatus.phase.
[[nodiscard]] const char* teleopPhaseName(std::uint8_t phase);

/// One JSON object: robot, phase, fingers, the counters under their
/// TeleopCounters names, frame_rate_hz, the two latency summaries (`_us`
/// keys), failure. The stamp is left out (it is the sender's clock).
[[nodiscard]] nlohmann::json teleopStatusToJson(const TeleopStatus& status);

}  // namespace skillsynth::host::dds
