#pragma once
// `swap-search`: the keyframe tape's parameters (keyframe_tape.hpp) searched
// with the project's CMA-ES (host/learn/cma_es.hpp) for consistent swaps
// without drops at the study's slow pace. Each evaluation plays the looped
// raw tape on the physics bench (bench_run.hpp) and scores it with the swap
// detector. Non-RT host code.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "skillsynth/host/learn/cma_es.hpp"
#include "skillsynth/host/physics/bench_run.hpp"
#include "skillsynth/host/physics/swap_suite.hpp"

namespace skillsynth::host::physics {

struct SwapSearchOptions {
  double period_s = 7.5;   ///< the tape's loop (one swap in the study's pace)
  double periods = 2.0;    ///< tape periods played per evaluation
  std::uint64_t seed = 1;  ///< CMA-ES's
  long budget = 600;       ///< evaluations
  double sigma0 = 0.15;
  /// Start from these parameters (a tape's, keyframeParams); empty: the
  /// hand-made tray gait of initialKeyframes().
  Eigen::VectorXd x0;
  /// Perturbations each candidate is played on (nominal by default); the
  /// score is the worst of them, so a candidate must work on all.
  std::vector<Perturbation> suite = nominalSuite();
};

/// Score of one evaluation (smaller is better): minus the swaps and the net
/// turn reached in half-turns; a drop adds 2 plus the share of the run it
/// cut short, so surviving longer always scores better.
struct SwapScore {
  double f = 0.0;
  SwapCount count;
};
[[nodiscard]] SwapScore scoreSwapRun(const SwapCount& count, double run_s);

struct SwapSearchProgress {
  learn::CmaProgress cma;
  int best_swaps = 0;
  bool best_dropped = true;
};

struct SwapSearchResult {
  Eigen::VectorXd best_x;
  double best_f = 0.0;
  int best_swaps = 0;  ///< of the best candidate, worst over the suite
  bool best_dropped = true;
  long evaluations = 0;
  double wall_s = 0.0;
  double simulated_s = 0.0;
  std::string stop_reason;
  Recording tape;  ///< the best candidate's tape
};

[[nodiscard]] SwapSearchResult searchSwapTape(
    const BenchModel& model, const SwapSearchOptions& options,
    const std::function<void(const SwapSearchProgress&)>& progress = {});

}  // namespace skillsynth::host::physics
