#include "swap_bench_plan.hpp"

#include <algorithm>
#include <stdexcept>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/physics/improved_preparation.hpp"

namespace skillsynth::cli {
namespace {

namespace physics = host::physics;
namespace traj = host::traj;

std::vector<physics::TapeCondition> benchConditions(
    const SwapBenchOptions& o, const std::optional<traj::PrepareOptions>& improved) {
  const double alpha = o.speedup > 0.0 ? o.speedup : improved ? improved->speedup : 0.0;
  if (o.ablate_kicks && alpha <= 0.0) {
    throw std::invalid_argument("--ablate-kicks needs --speedup or --improved");
  }
  std::vector<physics::TapeCondition> conditions;
  if (alpha > 0.0) {
    // A tape swap-improve --no-kicks wrote ("kicks off") was judged without
    // its kicks: --improved plays that, and --ablate-kicks adds it with them.
    const bool judged_with_kicks = !improved || improved->kicks;
    if (judged_with_kicks || o.ablate_kicks) {
      conditions.push_back(physics::preparedCondition(alpha));
    }
    if (!judged_with_kicks || o.ablate_kicks) {
      physics::TapeCondition no_kicks = physics::preparedCondition(alpha);
      no_kicks.name += "_no_kicks";
      no_kicks.prepare.kicks = false;
      conditions.push_back(no_kicks);
    }
  } else {
    conditions = physics::studyConditions(o.alphas);
  }
  for (physics::TapeCondition& c : conditions) {
    c.prepare.kick_threshold_rad = o.kick_threshold_deg * traj::kRadPerDeg;
    // Explicit options first, then the tape's swap-improve line, then
    // prepare's defaults.
    const traj::PrepareOptions defaults = improved.value_or(c.prepare);
    c.prepare.sigma2_s2 = o.sigma2_s2.value_or(defaults.sigma2_s2);
    c.prepare.kernels_per_s = o.kernels_per_s.value_or(defaults.kernels_per_s);
    c.prepare.loop_blend_s = o.loop_blend_s.value_or(defaults.loop_blend_s);
  }
  return conditions;
}

std::vector<physics::Perturbation> benchSuite(const SwapBenchOptions& o) {
  std::vector<physics::Perturbation> suite =
      o.nominal ? physics::nominalSuite() : physics::perturbationSuite(o.suite, o.held_out ? 1 : 0);
  if (o.only.empty()) {
    return suite;
  }
  if (o.nominal) {
    throw std::invalid_argument("--only picks perturbations of the suite; --nominal has none");
  }
  std::vector<physics::Perturbation> kept;
  for (const std::string& name : o.only) {
    const auto it = std::find_if(suite.begin(), suite.end(),
                                 [&](const physics::Perturbation& p) { return p.name == name; });
    if (it == suite.end()) {
      throw std::invalid_argument("--only: no perturbation '" + name + "' in the suite of " +
                                  std::to_string(suite.size()));
    }
    kept.push_back(*it);
  }
  return kept;
}

}  // namespace

SwapBenchPlan planSwapBench(const SwapBenchOptions& o, const host::Recording& tape) {
  SwapBenchPlan plan;
  if (o.improved) {
    const std::optional<physics::ImprovedPlayback> playback =
        physics::improvedPlayback(tape, o.tape);
    if (!playback) {
      throw host::InputError(
          host::locate(o.tape, 0,
                       "no '# swap-improve:' line, so no preparation for --improved (swap-improve "
                       "writes it into the tapes it improves)"));
    }
    plan.improved = playback->prepare;
    plan.lead_in = playback->lead_in;  // the tape is played as it was judged
  }
  plan.lead_in.seconds = o.lead_in_s.value_or(plan.lead_in.seconds);
  plan.lead_in.from_rate = o.lead_in_from.value_or(plan.lead_in.from_rate);
  try {
    physics::checkLeadIn(plan.lead_in);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--lead-in-s / --lead-in-from: " + std::string(e.what()));
  }
  plan.conditions = benchConditions(o, plan.improved);
  plan.suite = benchSuite(o);
  plan.seeds = o.nominal ? 1 : o.seeds;
  return plan;
}

}  // namespace skillsynth::cli
