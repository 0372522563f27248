#pragma once
// The randomisation suite of the swap bench and the study's conditions
// (issue 16): each condition is the tape prepared one way (host/traj
// prepare), run over the suite's perturbations, each with several seeds, and
// scored by the swap detector. Non-RT host code.

#include <string>
#include <vector>

#include "skillsynth/host/physics/bench_run.hpp"
#include "skillsynth/host/physics/swap_detector.hpp"
#include "skillsynth/host/recording.hpp"
#include "skillsynth/host/traj/prepare.hpp"

namespace skillsynth::host::physics {

/// One perturbation of the nominal scene, with a name for the table.
struct Perturbation {
  std::string name;
  RunConditions conditions;
};

/// What a run's conditions change, in numbers: "Kp x1.12", "balls a -2.4 mm
/// x, b -2.4 mm x", "ball large_metal", ...; "nominal" when nothing. The
/// held-out suite keeps the training suite's names for the same kinds at
/// other magnitudes and directions (its kp_plus_20 is Kp x1.12), so a run is
/// reported with both. The A/D noise seed is not a change.
[[nodiscard]] std::string describeConditions(const RunConditions& c);

/// The nominal condition alone.
[[nodiscard]] std::vector<Perturbation> nominalSuite();
/// `count` perturbations (1..kMaxSuite): initial ball positions, the study's
/// other balls, ball size, mass and friction, hand tilt +-3 deg, PD gains
/// +-20 %, in a fixed order, so suite N is the first N of suite N + 1.
/// `variant` > 0 gives a second, different suite of the same kinds (shifted
/// magnitudes and directions), for judging on conditions an optimiser never
/// saw. Throws std::invalid_argument outside 1..kMaxSuite.
[[nodiscard]] std::vector<Perturbation> perturbationSuite(int count, int variant = 0);
inline constexpr int kMaxSuite = 16;

/// The conditions of `p` with seed `seed` (>= 1): the A/D noise, and the
/// balls' start moved by up to 1 mm, so repeated runs of one perturbation are
/// different runs of a chaotic system (the bench and the searches agree).
[[nodiscard]] RunConditions seededConditions(const Perturbation& p, int seed);

/// How a condition prepares the tape.
struct TapeCondition {
  std::string name;  ///< "raw", "smooth_no_kicks", "smooth_kicks", "speedup_2.5", ...
  traj::PrepareOptions prepare;
};

/// The study's conditions: raw looped, smoothed without kicks, smoothed with
/// kicks, then the speed-up sweep at `alphas`.
[[nodiscard]] std::vector<TapeCondition> studyConditions(const std::vector<double>& alphas);
/// Condition 3 (smoothing + kicks) at speed-up `alpha`.
[[nodiscard]] TapeCondition preparedCondition(double alpha);

/// The tape of one condition, ready to play. Throws InputError as prepare.
[[nodiscard]] ActuatorTape prepareForBench(const Recording& tape, const std::string& name,
                                           const TapeCondition& condition,
                                           const hal::RobotConfig& robot);

/// Swaps a clean run must make: more than half the `reference_swaps` the
/// nominal condition makes with the same tape (seed 1), and at least one. A
/// run whose balls never move (a light ball the fingers cannot roll) is not
/// clean, however long it keeps them.
[[nodiscard]] int requiredSwaps(int reference_swaps);

struct RunScore {
  std::string perturbation;
  std::string conditions;  ///< describeConditions of the run
  std::uint64_t seed = 0;
  SwapCount count;
  RunResult run;           ///< without its trace unless kept
  int required_swaps = 1;  ///< requiredSwaps of the condition's nominal run
  /// No drop, no fault, no divergence, and it swapped: required_swaps or more.
  [[nodiscard]] bool clean() const {
    return !count.dropped && run.fault == "none" && !run.diverged && count.swaps >= required_swaps;
  }
};

struct ConditionScore {
  std::string condition;
  std::vector<RunScore> runs;
  int swaps = 0;
  int drops = 0;
  int clean_runs = 0;
  double swaps_per_minute = 0.0;  ///< mean over the runs
  double tracking_rms_rad = 0.0;  ///< mean over the runs
  double tracking_max_rad = 0.0;  ///< worst over the runs
  /// Perturbations whose every seed was clean.
  int clean_perturbations = 0;
  int reference_swaps = 0;  ///< the nominal run's (seed 1)
  int required_swaps = 1;   ///< of a clean run: requiredSwaps(reference_swaps)
  int perturbations = 0;
  double simulated_s = 0.0;
  double wall_s = 0.0;
  double cpu_s = 0.0;
};

/// Runs one prepared tape over a suite x seeds (`first_seed` ..
/// first_seed + seeds - 1, so seeds never looked at can be held out).
/// `keep_trace_of_first` keeps the first run's trace (for --trace). The
/// nominal condition (seed 1 whatever `first_seed`, so every seed range is
/// judged against the same reference) is played first as the reference for
/// requiredSwaps (the suite's own first run when the suite is the nominal
/// one; not counted otherwise).
/// Throws std::invalid_argument for a first_seed below 1.
[[nodiscard]] ConditionScore scoreCondition(const BenchModel& model, const ActuatorTape& tape,
                                            const std::string& condition_name,
                                            const std::vector<Perturbation>& suite, int seeds,
                                            const RunOptions& options,
                                            bool keep_trace_of_first = false, int first_seed = 1);

}  // namespace skillsynth::host::physics
