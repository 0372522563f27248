#include "swap_improve_report.hpp"

namespace skillsynth::cli {

namespace physics = host::physics;

nlohmann::json validationJson(const physics::SuiteValidation& v) {
  return {{"runs", v.runs},
          {"clean_runs", v.clean_runs},
          {"reference_swaps", v.reference_swaps},
          {"required_swaps", physics::requiredSwaps(v.reference_swaps)},
          {"swaps", v.swaps},
          {"min_swaps", v.min_swaps},
          {"swaps_per_minute", v.swaps_per_minute},
          {"swap_period_s", v.swaps_per_minute > 0 ? 60.0 / v.swaps_per_minute : 0.0},
          {"mean_swap_period_s", v.mean_period_s}};
}

nlohmann::json leadInJson(const physics::PlaybackLeadIn& l) {
  if (!l.active()) {
    return nullptr;
  }
  return {{"seconds", l.seconds}, {"from_rate", l.from_rate}, {"lag_s", physics::leadInLagS(l)}};
}

bool holdoutClean(const physics::SwapImproveResult& r) {
  return r.holdout.runs > 0 && r.holdout.clean_runs == r.holdout.runs;
}

nlohmann::json improveReportJson(const SwapImproveCliOptions& o,
                                 const std::map<std::string, double>& weights,
                                 const physics::SwapImproveResult& r) {
  nlohmann::json kicks = nlohmann::json::array();
  for (int j = 0; j < physics::kKicks; ++j) {
    kicks.push_back(
        {{"amplitude_rad", r.best.kick_amplitude_rad[j]}, {"instant", r.best.kick_instant[j]}});
  }
  nlohmann::json stages = nlohmann::json::array();
  for (const physics::CurriculumStage& s : r.stages) {
    stages.push_back({{"alpha", s.alpha},
                      {"reached_alpha", s.reached_alpha},
                      {"tape_period_s", o.period_s / s.alpha},
                      {"clean_runs", s.clean_runs},
                      {"runs", s.runs},
                      {"swaps_per_minute", s.swaps_per_minute},
                      {"kept", s.kept}});
  }
  return nlohmann::json{{"tape", o.tape},
                        {"output", o.output},
                        {"seed", o.seed},
                        {"budget", o.budget},
                        {"evaluations", r.search.evaluations},
                        {"generations", r.search.generations},
                        {"alpha", r.best.alpha},
                        {"tape_period_s", o.period_s / r.best.alpha},
                        {"sigma2_s2", r.best.sigma2_s2},
                        {"kernels_per_s", r.best.kernels_per_s},
                        {"loop_blend_s", r.best.loop_blend_s},
                        {"start_protocol", o.start_protocol},
                        {"free_keyframes", o.free_keyframes},
                        {"validate_best_draw", o.validate_best_draw},
                        {"no_kicks", o.no_kicks},
                        {"weights", weights},
                        {"lead_in", leadInJson(o.lead_in)},
                        {"kicks", kicks},
                        {"stages", stages},
                        {"training_start", validationJson(r.start_training)},
                        {"training", validationJson(r.search.best)},
                        {"training_s", o.validate_seconds},
                        {"training_seeds", o.validate_seeds},
                        {"holdout_start", validationJson(r.start)},
                        {"holdout", validationJson(r.holdout)},
                        {"holdout_s", o.holdout_seconds},
                        {"holdout_seeds", o.holdout_seeds},
                        {"holdout_clean", holdoutClean(r)},
                        {"search_wall_s", r.search.wall_s},
                        {"search_simulated_s", r.search.simulated_s},
                        {"holdout_wall_s", r.holdout_wall_s},
                        {"holdout_simulated_s", r.holdout_simulated_s}};
}

}  // namespace skillsynth::cli
