#include "swap_improve_plan.hpp"

#include <sstream>
#include <stdexcept>

namespace skillsynth::cli {
namespace {

namespace physics = host::physics;

// A curriculum that starts above its end, or a stage that does not raise the
// speed-up, would search nothing: refused before the first candidate.
void checkSpeedUps(const SwapImproveCliOptions& o) {
  std::ostringstream message;
  if (o.start_alpha > o.max_alpha) {
    message << "--alpha " << o.start_alpha << " is above --max-alpha " << o.max_alpha;
    throw std::invalid_argument(message.str());
  }
  for (const double a : o.stages) {
    if (a <= o.start_alpha || a > o.max_alpha) {
      message << "--stages: " << a << " is not above --alpha " << o.start_alpha
              << " and at most --max-alpha " << o.max_alpha;
      throw std::invalid_argument(message.str());
    }
  }
}

}  // namespace

physics::SwapImproveOptions planSwapImprove(const SwapImproveCliOptions& o,
                                            const Eigen::VectorXd& keyframes,
                                            const hal::RobotConfig& robot) {
  physics::SwapImproveOptions options;
  options.search.suite = physics::perturbationSuite(o.suite);
  options.holdout = physics::perturbationSuite(o.suite, 1);
  for (const std::string& w : o.weights) {
    physics::parseConditionWeight(w, options.search.suite, options.search.weights);
  }
  options.search.x0 = physics::improveStart(keyframes, o.start_alpha, o.free_keyframes);
  options.search.x0[physics::ImproveLayout::kLoopBlend] = o.loop_blend_s;
  options.search.run_base.start = physics::parseStartProtocol(o.start_protocol);
  physics::checkLeadIn(o.lead_in);
  options.search.run_base.lead_in = o.lead_in;
  options.search.x0[physics::ImproveLayout::kSigma2] = o.sigma2_s2;
  options.search.x0[physics::ImproveLayout::kKernels] = o.kernels_per_s;
  if (o.free_keyframes) {
    physics::improveBoundsWithKeyframes(o.max_alpha, robot, options.search.lower,
                                        options.search.upper);
  } else {
    physics::improveBounds(o.max_alpha, options.search.lower, options.search.upper);
  }
  checkSpeedUps(o);
  options.stages = o.stages;
  options.stage_budget = o.stage_budget;
  options.stage_slack = o.stage_slack;
  options.stage_retries = o.stage_retries;
  options.kicks = !o.no_kicks;
  options.period_s = o.period_s;
  options.max_alpha = o.max_alpha;
  options.holdout_seeds = o.holdout_seeds;
  options.holdout_s = o.holdout_seconds;
  options.search.seed = o.seed;
  options.search.budget = o.budget;
  options.search.sigma0 = o.sigma0;
  options.search.population = o.population;
  options.search.per_evaluation = o.per_eval;
  options.search.validate_every = o.validate_every;
  options.search.run_s = o.seconds;
  options.search.validate_s = o.validate_seconds;
  options.search.validate_seeds = o.validate_seeds;
  options.search.validate_best_draw = o.validate_best_draw;
  return options;
}

}  // namespace skillsynth::cli
