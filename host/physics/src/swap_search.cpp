#include "skillsynth/host/physics/swap_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "skillsynth/host/physics/keyframe_tape.hpp"
#include "skillsynth/host/physics/wave_gait.hpp"

namespace skillsynth::host::physics {

ActuatorTape keyframeCandidateTape(const BenchModel& model, const Eigen::VectorXd& x,
                                   double period_s, double speedup) {
  const Recording rec = keyframeTape(x, period_s, model.robot, "swap-search candidate");
  try {
    const TapeCondition condition =
        speedup > 0.0 ? preparedCondition(speedup) : studyConditions({}).front();
    return prepareForBench(rec, "swap-search candidate", condition, model.robot);
  } catch (const std::exception&) {
    return {};
  }
}

SwapScore scoreSwapRun(const SwapCount& count, double run_s) {
  SwapScore s;
  s.count = count;
  // Progress towards the next swap in the main direction, in half-turns.
  const double dir = count.direction != 0 ? count.direction : (count.net_turn_rad >= 0 ? 1 : -1);
  const double turn = dir * count.net_turn_rad / std::numbers::pi;
  const double partial = std::clamp(turn - count.swaps, 0.0, 1.0);
  s.f = -static_cast<double>(count.swaps) - 0.5 * partial + 0.5 * count.reverse_swaps;
  if (count.dropped) {
    const double cut = run_s > 0.0 ? std::clamp(1.0 - count.drop_t_s / run_s, 0.0, 1.0) : 1.0;
    s.f += 2.0 + cut + 0.5 * static_cast<double>(count.swaps);  // swaps before a drop count half
  }
  return s;
}

Recording swapSearchRecording(const BenchModel& model, const SwapSearchOptions& options,
                              const Eigen::VectorXd& point) {
  // The provenance: every option that decides the result, as the command
  // line that repeats it.
  std::ostringstream how;
  how << "found by skillsynth swap-search --seed " << options.seed << " --budget " << options.budget
      << " --suite " << options.suite.size() << " --per-eval " << options.per_evaluation
      << " --periods " << options.periods << " --validate-every " << options.validate_every
      << " --validate-periods " << options.validate_periods << " --validate-seeds "
      << options.validate_seeds << " --sigma " << options.sigma0 << " --period "
      << options.period_s;
  if (options.wave_family) {
    how << " --family wave";
  }
  if (options.speedup > 0.0) {
    how << " --speedup " << options.speedup;
  }
  if (!options.from.empty()) {
    how << " --from " << options.from;
  }
  for (const auto& [name, w] : options.weights) {
    how << " --weight " << name << "=" << w;
  }
  if (options.validate_best_draw) {
    how << " --validate-best-draw";
  }
  const Eigen::VectorXd keyframes = options.wave_family ? waveKeyframes(point) : point;
  Recording tape = keyframeTape(keyframes, options.period_s, model.robot, how.str());
  if (options.wave_family) {
    std::ostringstream w;
    w.precision(6);
    w << "wave parameters (prox0 mid0 prox_amp mid_amp abd_amp abd0 theta inner_phase "
         "abd_phase kick):";
    for (Eigen::Index i = 0; i < point.size(); ++i) {
      w << ' ' << point[i];
    }
    tape.comments.push_back(w.str());
  }
  return tape;
}

SwapSearchResult searchSwapTape(const BenchModel& model, const SwapSearchOptions& options,
                                const std::function<void(const SwapSearchProgress&)>& progress) {
  SuiteSearchOptions o;
  o.seed = options.seed;
  o.budget = options.budget;
  o.sigma0 = options.sigma0;
  o.population = options.population;
  if (options.wave_family) {
    waveBounds(o.lower, o.upper);
    o.x0 = options.x0.size() > 0 ? options.x0 : waveStart();
  } else {
    keyframeBounds(model.robot, o.lower, o.upper);
    o.x0 = options.x0.size() > 0 ? options.x0 : initialKeyframes();
  }
  if (o.x0.size() != o.lower.size()) {
    throw std::invalid_argument("swap-search: the start has " + std::to_string(o.x0.size()) +
                                " parameters, the search " + std::to_string(o.lower.size()));
  }
  o.suite = options.suite;
  o.per_evaluation = options.per_evaluation;
  o.validate_every = options.validate_every;
  o.validate_seeds = options.validate_seeds;
  o.weights = options.weights;
  o.validate_best_draw = options.validate_best_draw;
  const double played_period_s =
      options.speedup > 0.0 ? options.period_s / options.speedup : options.period_s;
  o.run_s = played_period_s * options.periods;
  o.validate_s = played_period_s * options.validate_periods;
  SuiteSearchProblem problem;
  problem.tape = [&](const Eigen::VectorXd& x) {
    return keyframeCandidateTape(model, options.wave_family ? waveKeyframes(x) : x,
                                 options.period_s, options.speedup);
  };
  problem.run_score = [](const SwapCount& c, const RunResult& r, double run_s, double) {
    return scoreSwapRun(c, run_s).f + (r.fault != "none" || r.diverged ? 3.0 : 0.0);
  };
  // A validation that beats every earlier one (the start's first) is the
  // result so far: handed out at once, so a search stopped early keeps it.
  double checkpointed_merit = -std::numeric_limits<double>::infinity();
  const auto on_progress = [&](const SuiteSearchProgress& p) {
    if (options.checkpoint && p.validated && p.best.merit() > checkpointed_merit) {
      checkpointed_merit = p.best.merit();
      options.checkpoint(swapSearchRecording(model, options, p.best_x), p);
    }
    if (progress) {
      progress(p);
    }
  };
  const SuiteSearchResult r = searchOverSuite(model, o, problem, on_progress);
  SwapSearchResult result;
  result.best_x = options.wave_family ? waveKeyframes(r.best_x) : r.best_x;
  if (options.wave_family) {
    result.best_wave = r.best_x;
  }
  result.best = r.best;
  result.evaluations = r.evaluations;
  result.generations = r.generations;
  result.wall_s = r.wall_s;
  result.simulated_s = r.simulated_s;
  result.tape = swapSearchRecording(model, options, r.best_x);
  return result;
}

}  // namespace skillsynth::host::physics
