#pragma once
// `swap-search`: the keyframe tape's parameters (keyframe_tape.hpp) searched
// with the project's CMA-ES (host/learn/cma_es.hpp, its ask/tell interface)
// for consistent swaps without drops at the study's slow pace, judged over a
// randomisation suite rather than the nominal condition alone (a tape tuned
// on one condition of a chaotic system drops a ball under a 1 mm change).
//
// The loop is suite_search.hpp's: a few conditions per generation for a
// short window of `periods` tape periods, the mean validated on the whole
// suite for `validate_periods`. Non-RT host code; one thread.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "skillsynth/host/physics/bench_run.hpp"
#include "skillsynth/host/physics/suite_search.hpp"
#include "skillsynth/host/physics/swap_suite.hpp"

namespace skillsynth::host::physics {

using SwapSearchProgress = SuiteSearchProgress;

struct SwapSearchOptions {
  double period_s = 7.5;  ///< the tape's loop (one swap in the study's pace)
  double periods = 2.0;   ///< (played) tape periods per evaluation
  /// 0: each candidate plays as the bench's condition 1 (the raw tape
  /// looped); > 0: as `swap-bench --speedup A` plays it (condition 3:
  /// smoothing + kicks, sped up by A), so the tape is searched for the speed
  /// it must survive. Periods are then the sped-up tape's (period_s / A).
  double speedup = 0.0;
  std::uint64_t seed = 1;  ///< CMA-ES's
  long budget = 600;       ///< evaluations (one evaluation plays per_evaluation runs)
  double sigma0 = 0.15;
  int population = 0;  ///< 0: CMA-ES's default for the dimension
  /// Start from these parameters (a tape's, keyframeParams); empty: the
  /// hand-made tray gait of initialKeyframes().
  Eigen::VectorXd x0;
  /// Search the ten parameters of the wave family (wave_gait.hpp) instead of
  /// the 59 keyframe parameters; x0 is then a wave point (empty: waveStart()).
  bool wave_family = false;
  /// The pool of perturbations the conditions are taken from (the nominal
  /// condition is always one of them).
  std::vector<Perturbation> suite = perturbationSuite(14);
  int per_evaluation = 4;  ///< conditions per evaluation, the nominal one included
  int validate_every = 4;  ///< generations between validations of the mean
  double validate_periods = 4.0;
  int validate_seeds = 1;  ///< seeds per condition in a validation
  /// A run's weight in a candidate's mean by condition (SuiteSearchOptions::weights).
  std::map<std::string, double> weights;
  bool validate_best_draw = false;  ///< SuiteSearchOptions::validate_best_draw
  /// The start's tape, when the search started from one: named in the
  /// written tape's provenance (empty: the start option is).
  std::string from;
  /// Called with the tape of each validated point that beats every earlier
  /// validation (the start's first, generation 0), i.e. the result so far
  /// (the progress's best and best_x), and the progress it was validated in:
  /// a search stopped early keeps it.
  std::function<void(const Recording& tape, const SuiteSearchProgress& progress)> checkpoint;
};

/// Score of one run (smaller is better): minus the swaps and the turn towards
/// the next one, in half-turns; half-turns the other way cost; a drop adds 2
/// plus the share of the run it cut short, so surviving longer always scores
/// better, and swaps before a drop count half.
struct SwapScore {
  double f = 0.0;
  SwapCount count;
};
[[nodiscard]] SwapScore scoreSwapRun(const SwapCount& count, double run_s);

struct SwapSearchResult {
  Eigen::VectorXd best_x;     ///< keyframe parameters of the best validated point
  Eigen::VectorXd best_wave;  ///< its wave parameters (wave_family only)
  SuiteValidation best;       ///< nominal + suite, validate_periods long
  long evaluations = 0;
  int generations = 0;
  double wall_s = 0.0;
  double simulated_s = 0.0;
  Recording tape;  ///< the best validated candidate's tape
};

/// A keyframe point's tape as the bench plays condition 1 (the raw tape
/// looped, after prepare's crop and loop blend), or condition 3 at
/// `speedup` when > 0; empty when prepare refuses it (idle throughout).
[[nodiscard]] ActuatorTape keyframeCandidateTape(const BenchModel& model, const Eigen::VectorXd& x,
                                                 double period_s, double speedup = 0.0);

/// The tape of a point of the search (a keyframe point, or a wave point with
/// wave_family), its comments the command line that repeats the search.
[[nodiscard]] Recording swapSearchRecording(const BenchModel& model,
                                            const SwapSearchOptions& options,
                                            const Eigen::VectorXd& point);

/// Throws std::invalid_argument as searchOverSuite, or for an x0 that is no
/// keyframe point.
[[nodiscard]] SwapSearchResult searchSwapTape(
    const BenchModel& model, const SwapSearchOptions& options,
    const std::function<void(const SwapSearchProgress&)>& progress = {});

}  // namespace skillsynth::host::physics
