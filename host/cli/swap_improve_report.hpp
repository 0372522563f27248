#pragma once
// `skillsynth swap-improve`'s report: the JSON object --json prints (what was
// searched, the point kept, its training and held-out figures beside the
// start's, the curriculum's stages), built from improveSkill's result.

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "skillsynth/host/physics/playback_lead_in.hpp"
#include "skillsynth/host/physics/suite_search.hpp"
#include "skillsynth/host/physics/swap_improve.hpp"
#include "swap_improve_plan.hpp"

namespace skillsynth::cli {

/// A validation's runs, clean runs, swaps and pace (its period per swap too).
[[nodiscard]] nlohmann::json validationJson(const host::physics::SuiteValidation& v);

/// null without one, so a report says whether the runs had a soft start.
[[nodiscard]] nlohmann::json leadInJson(const host::physics::PlaybackLeadIn& l);

/// Whether every held-out run was clean: the command's exit status.
[[nodiscard]] bool holdoutClean(const host::physics::SwapImproveResult& r);

/// The report of R, searched with O and the --weight WEIGHTS.
[[nodiscard]] nlohmann::json improveReportJson(const SwapImproveCliOptions& o,
                                               const std::map<std::string, double>& weights,
                                               const host::physics::SwapImproveResult& r);

}  // namespace skillsynth::cli
