#include "swap_search_report.hpp"

namespace skillsynth::cli {

namespace physics = host::physics;

bool searchFound(const physics::SwapSearchResult& r) {
  return r.best.clean_runs > 0 && r.best.min_swaps > 0;
}

nlohmann::json searchReportJson(const SwapSearchCliOptions& o,
                                const physics::SwapSearchOptions& options,
                                const physics::SwapSearchResult& r) {
  return nlohmann::json{{"output", o.output},
                        {"seed", o.seed},
                        {"budget", o.budget},
                        {"evaluations", r.evaluations},
                        {"generations", r.generations},
                        {"suite", o.suite},
                        {"per_evaluation", options.per_evaluation},
                        {"speedup", o.speedup},
                        {"evaluated_s", playedPeriodS(o) * o.periods},
                        {"validated_s", playedPeriodS(o) * o.validate_periods},
                        {"validated_seeds", o.validate_seeds},
                        {"validation_runs", r.best.runs},
                        {"clean_runs", r.best.clean_runs},
                        {"swaps", r.best.swaps},
                        {"min_swaps", r.best.min_swaps},
                        {"found", searchFound(r)},
                        {"family", o.family},
                        {"weights", options.weights},
                        {"validate_best_draw", o.validate_best_draw},
                        {"wall_s", r.wall_s},
                        {"simulated_s", r.simulated_s}};
}

std::string checkpointComment(const physics::SwapSearchProgress& p) {
  return "checkpoint: the best validated point after generation " + std::to_string(p.generation) +
         " (" + std::to_string(p.evaluations) +
         " evaluations): " + std::to_string(p.validation.clean_runs) + "/" +
         std::to_string(p.validation.runs) + " clean, " + std::to_string(p.validation.swaps) +
         " swaps";
}

}  // namespace skillsynth::cli
