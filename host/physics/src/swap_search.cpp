#include "skillsynth/host/physics/swap_search.hpp"

#include <chrono>
#include <cmath>
#include <numbers>

#include "skillsynth/host/physics/keyframe_tape.hpp"

namespace skillsynth::host::physics {

SwapScore scoreSwapRun(const SwapCount& count, double run_s) {
  SwapScore s;
  s.count = count;
  const double turn = std::abs(count.net_turn_rad) / std::numbers::pi;
  s.f = -static_cast<double>(count.swaps) - 0.5 * turn;
  if (count.dropped) {
    const double cut = run_s > 0.0 ? std::clamp(1.0 - count.drop_t_s / run_s, 0.0, 1.0) : 1.0;
    s.f += 2.0 + cut + 0.5 * static_cast<double>(count.swaps);  // swaps before a drop count half
  }
  return s;
}

SwapSearchResult searchSwapTape(const BenchModel& model, const SwapSearchOptions& options,
                                const std::function<void(const SwapSearchProgress&)>& progress) {
  SwapSearchResult result;
  RunOptions run;
  run.seconds = options.period_s * options.periods;
  int best_swaps = 0;
  bool best_dropped = true;
  double best_f = std::numeric_limits<double>::infinity();
  double simulated = 0.0;
  const auto objective = [&](const Eigen::VectorXd& x) {
    const Recording rec = keyframeTape(x, options.period_s, model.robot, "swap-search candidate");
    // Judged as the bench plays it in condition 1 (the raw tape looped, after
    // prepare's crop and loop blend), so the search and the bench agree.
    ActuatorTape tape;
    try {
      tape =
          prepareForBench(rec, "swap-search candidate", studyConditions({}).front(), model.robot);
    } catch (const std::exception&) {
      return 10.0;  // a candidate prepare refuses (idle throughout) is worse than any drop
    }
    double worst = -std::numeric_limits<double>::infinity();
    int swaps = std::numeric_limits<int>::max();
    bool dropped = false;
    for (const Perturbation& p : options.suite) {
      const RunResult r = runBench(model, tape, p.conditions, run);
      simulated += r.simulated_s;
      const SwapCount c = countSwaps(r.trace, 0.0);
      const SwapScore s = scoreSwapRun(c, run.seconds);
      worst = std::max(worst, s.f);
      swaps = std::min(swaps, c.swaps);
      dropped = dropped || c.dropped || r.fault != "none" || r.diverged;
    }
    if (worst < best_f) {
      best_f = worst;
      best_swaps = swaps;
      best_dropped = dropped;
    }
    return worst;
  };
  learn::CmaEsOptions cma;
  cma.sigma0 = options.sigma0;
  cma.seed = options.seed;
  cma.max_evaluations = options.budget;
  keyframeBounds(model.robot, cma.lower, cma.upper);
  const Eigen::VectorXd start = options.x0.size() > 0 ? options.x0 : initialKeyframes();
  Eigen::VectorXd x0 = start.cwiseMax(cma.lower).cwiseMin(cma.upper);
  const auto wall0 = std::chrono::steady_clock::now();
  const learn::CmaEsResult r =
      learn::minimizeCmaEs(objective, x0, cma, [&](const learn::CmaProgress& p) {
        if (progress) {
          progress(SwapSearchProgress{p, best_swaps, best_dropped});
        }
        return true;
      });
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  result.best_x = r.best_x;
  result.best_f = r.best_f;
  result.best_swaps = best_swaps;
  result.best_dropped = best_dropped;
  result.evaluations = r.evaluations;
  result.simulated_s = simulated;
  result.stop_reason = learn::cmaStopName(r.reason);
  result.tape =
      keyframeTape(r.best_x, options.period_s, model.robot,
                   "found by skillsynth swap-search --seed " + std::to_string(options.seed) +
                       " --budget " + std::to_string(options.budget));
  return result;
}

}  // namespace skillsynth::host::physics
