#pragma once
// A CMA-ES search judged over a randomisation suite, budgeted for a shared
// CPU; swap-search (the keyframe tape) and swap-improve (the prepared tape's
// free parameters) are this loop with their own tape and run score. It uses
// the project's one CMA-ES (host/learn/cma_es.hpp) through its ask/tell
// interface, so it can play a generation's candidates on the same
// conditions and validate the distribution's mean.
//
//   - each generation plays every candidate on the same few conditions: the
//     nominal one and `per_evaluation - 1` taken in turn from the suite, each
//     with the generation's seed (A/D noise and a start jitter), for a short
//     window; a candidate's f is the mean of its runs' scores, so a
//     generation's ranking is fair and the suite is covered over generations;
//   - every `validate_every` generations (and after the last) the mean,
//     clamped to the box, is played on the nominal condition and the whole
//     suite for a longer window; the best validated point is the result (the
//     best single draw of a noisy objective is mostly luck).
// Non-RT host code; one thread (the caller pins it).

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "skillsynth/host/physics/bench_run.hpp"
#include "skillsynth/host/physics/swap_suite.hpp"

namespace skillsynth::host::physics {

struct SuiteSearchOptions {
  std::uint64_t seed = 1;  ///< CMA-ES's
  long budget = 400;       ///< candidates evaluated (each plays per_evaluation runs)
  double sigma0 = 0.15;
  int population = 0;  ///< 0: CMA-ES's default for the dimension
  Eigen::VectorXd x0;
  Eigen::VectorXd lower;  ///< box of x (same size as x0)
  Eigen::VectorXd upper;
  std::vector<Perturbation> suite;  ///< the pool; the nominal condition is added
  int per_evaluation = 4;           ///< runs per candidate, the nominal one included
  int validate_every = 4;           ///< generations
  double run_s = 15.0;              ///< simulated tape time per run while searching
  double validate_s = 30.0;         ///< per validation run
  /// Seeds per condition in a validation: the bench judges a tape over five
  /// seeds of 60 s, and one short seed ranked means that then failed there.
  int validate_seeds = 1;
  /// Every run's options but its length (the start protocol, the settling).
  RunOptions run_base;
  /// A run's weight in its candidate's mean, by its condition's name ("nominal"
  /// or a perturbation of `suite`; absent: 1). Where every candidate drops on
  /// a few conditions the drop's timing is their only signal, and the mean
  /// over all conditions drowns it in the others' turn progress; weighting
  /// them ranks by it. Validations count every run alike, so the result is
  /// still the point clean on most of the whole suite.
  std::map<std::string, double> weights;
  /// Also validate, beside the mean, the best draw (lowest f) since the last
  /// validation, the same way: the mean steps a fraction of the way to the
  /// good draws, and one draw clean where every other drops can be a gait the
  /// mean takes generations to reach. Either validated point can be the
  /// result; a draw's f alone never picks it.
  bool validate_best_draw = false;
};

/// A tape played on the nominal condition and a suite.
struct SuiteValidation {
  int runs = 0;
  /// No drop, no fault, no divergence, and requiredSwaps of the nominal
  /// run (seed 1) or more.
  int clean_runs = 0;
  int reference_swaps = 0;        ///< the nominal run's (seed 1)
  int swaps = 0;                  ///< over the clean runs
  int min_swaps = 0;              ///< fewest in a clean run (0 without one)
  double swaps_per_minute = 0.0;  ///< mean over the clean runs
  double mean_period_s = 0.0;     ///< mean over the clean runs with two swaps or more
  /// Larger is better: every clean run outweighs any pace, then swaps per minute.
  [[nodiscard]] double merit() const { return 1000.0 * clean_runs + swaps_per_minute; }
};

/// How a point becomes a tape (empty: a point the tape's making refuses,
/// scored worse than any drop) and how one run scores (smaller is better;
/// `tape_period_s` is one loop of the tape played, ActuatorTape::periodS).
struct SuiteSearchProblem {
  std::function<ActuatorTape(const Eigen::VectorXd& x)> tape;
  std::function<double(const SwapCount& count, const RunResult& run, double run_s,
                       double tape_period_s)>
      run_score;
};

/// Once for the start (generation 0, validated) and then once per generation.
struct SuiteSearchProgress {
  int generation = 0;
  long evaluations = 0;
  long budget = 0;
  double generation_best_f = 0.0;
  double generation_mean_f = 0.0;
  double sigma = 0.0;
  std::vector<std::string> conditions;  ///< of this generation
  bool validated = false;               ///< the mean was validated this generation
  SuiteValidation validation;           ///< the mean's, when validated
  SuiteValidation best;                 ///< the best validated so far
  Eigen::VectorXd best_x;               ///< its point
  Eigen::VectorXd mean;                 ///< the distribution's mean, clamped to the box
  /// validate_best_draw: the best draw since the last validation (in the
  /// box), its f and its validation, when validated this generation.
  bool draw_validated = false;
  Eigen::VectorXd draw;
  double draw_f = 0.0;
  SuiteValidation draw_validation;
  double wall_s = 0.0;
  double simulated_s = 0.0;
};

struct SuiteSearchResult {
  Eigen::VectorXd best_x;  ///< the best validated point (x0 if none beat it)
  SuiteValidation best;
  long evaluations = 0;
  int generations = 0;
  double wall_s = 0.0;
  double simulated_s = 0.0;
};

/// Plays `tape` on the nominal condition and `suite`, `seeds` seeds each
/// (seededConditions), for `seconds`, each run otherwise as `run_base`. An
/// empty tape scores no clean run. Adds the simulated time to *simulated_s
/// when given.
[[nodiscard]] SuiteValidation validateOnSuite(const BenchModel& model, const ActuatorTape& tape,
                                              const std::vector<Perturbation>& suite, int seeds,
                                              double seconds, double* simulated_s = nullptr,
                                              const RunOptions& run_base = {});

/// The weighted mean of one candidate's run scores, `names[i]` the condition
/// of `scores[i]` (a name without a weight counts 1). Throws
/// std::invalid_argument for sizes that differ or no run.
[[nodiscard]] double weightedRunMean(const std::vector<std::string>& names,
                                     const std::vector<double>& scores,
                                     const std::map<std::string, double>& weights);

/// `NAME=W` (W > 0, finite, NAME "nominal" or one of `suite`) into `weights`;
/// throws InputError naming the field for anything else.
void parseConditionWeight(const std::string& text, const std::vector<Perturbation>& suite,
                          std::map<std::string, double>& weights);

/// Throws std::invalid_argument for per_evaluation, validate_every or validate_seeds < 1,
/// an empty suite, x0 and the box of different sizes, or a weight that is not
/// positive or names no condition of the suite.
[[nodiscard]] SuiteSearchResult searchOverSuite(
    const BenchModel& model, const SuiteSearchOptions& options, const SuiteSearchProblem& problem,
    const std::function<void(const SuiteSearchProgress&)>& progress = {});

}  // namespace skillsynth::host::physics
