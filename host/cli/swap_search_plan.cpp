#include "swap_search_plan.hpp"

#include <stdexcept>

#include "skillsynth/host/physics/keyframe_tape.hpp"
#include "skillsynth/host/physics/wave_gait.hpp"
#include "skillsynth/host/recording.hpp"

namespace skillsynth::cli {

namespace physics = host::physics;

physics::SwapSearchOptions planSwapSearch(const SwapSearchCliOptions& o) {
  physics::SwapSearchOptions options;
  options.wave_family = o.family == "wave";
  if (!o.from.empty()) {
    if (options.wave_family) {
      throw std::invalid_argument(
          "--from starts the keyframe search; --family wave starts at "
          "the family's own start");
    }
    options.x0 = physics::keyframeParams(host::readRecording(o.from), o.from);
  } else if (o.start == "wave" && !options.wave_family) {
    options.x0 = physics::waveKeyframes(physics::waveStart());
  }
  options.suite = o.suite > 0 ? physics::perturbationSuite(o.suite) : physics::nominalSuite();
  for (const std::string& w : o.weights) {
    physics::parseConditionWeight(w, options.suite, options.weights);
  }
  options.seed = o.seed;
  options.budget = o.budget;
  options.period_s = o.period_s;
  options.periods = o.periods;
  options.sigma0 = o.sigma0;
  options.per_evaluation = o.suite > 0 ? o.per_eval : 1;
  options.validate_every = o.validate_every;
  options.validate_periods = o.validate_periods;
  options.validate_seeds = o.validate_seeds;
  options.from = o.from;
  options.population = o.population;
  options.speedup = o.speedup;
  options.validate_best_draw = o.validate_best_draw;
  return options;
}

double playedPeriodS(const SwapSearchCliOptions& o) {
  return o.speedup > 0.0 ? o.period_s / o.speedup : o.period_s;
}

}  // namespace skillsynth::cli
