#pragma once
// `skillsynth swap-search`'s report: the JSON object --json prints and the
// comment a --checkpoint tape carries, built from the search's result and
// progress.

#include <nlohmann/json.hpp>
#include <string>

#include "skillsynth/host/physics/swap_search.hpp"
#include "swap_search_plan.hpp"

namespace skillsynth::cli {

/// A tape was found when a validated run of it was clean and swapped: the
/// command's exit status.
[[nodiscard]] bool searchFound(const host::physics::SwapSearchResult& r);

/// The report of R, searched with O as OPTIONS.
[[nodiscard]] nlohmann::json searchReportJson(const SwapSearchCliOptions& o,
                                              const host::physics::SwapSearchOptions& options,
                                              const host::physics::SwapSearchResult& r);

/// The comment a checkpoint tape written after progress P carries, so it is
/// not taken for a finished search's.
[[nodiscard]] std::string checkpointComment(const host::physics::SwapSearchProgress& p);

}  // namespace skillsynth::cli
