#pragma once
// What `skillsynth embody` makes of a mapping: the joint trajectory as a
// recording CSV (its comments say whether every check passed), the --json
// object, and the lines of text.

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "embody_options.hpp"
#include "skillsynth/host/learn/embodiment.hpp"
#include "skillsynth/host/learn/embodiment_target.hpp"
#include "skillsynth/host/recording.hpp"

namespace skillsynth::cli {

/// The joint trajectory in rad, one column per joint of `target`; the
/// comments name the command and its first failure, if any.
[[nodiscard]] host::Recording embodiedRecording(const EmbodyCliOptions& o,
                                                const host::learn::EmbodimentTarget& target,
                                                const host::learn::EmbodimentResult& r);

/// --json's object; `written`: whether -o was written (else "output" is null).
[[nodiscard]] nlohmann::json embodyReportJson(const EmbodyCliOptions& o, const std::string& robot,
                                              const host::learn::EmbodimentResult& r, bool written);

/// The summary without --json: the map found, the checks, each failure and
/// limit not checked, what was written and drawn.
void printEmbodyReport(std::ostream& out, const EmbodyCliOptions& o, const std::string& robot,
                       const host::learn::EmbodimentResult& r, bool written);

}  // namespace skillsynth::cli
