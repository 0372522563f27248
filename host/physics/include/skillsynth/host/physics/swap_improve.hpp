#pragma once
// `swap-improve`: the robot improves its own skill (issue 16, beyond the
// study). CMA-ES (suite_search.hpp's loop) over the free parameters of the
// prepared tape:
//   x = [log2 alpha] [4 kick amplitudes, rad] [4 kick instants, of the period]
//       [sigma^2 of the smoothing kernels, s^2] [kernels per second]
//       [loop blend, s of the played tape]
//       (free keyframes only) [the keyframe tape's timing shifts and angles]
// maximising swaps per minute with no drop over a randomisation suite (many
// conditions and seeds: the system is chaotic), then judged once on a second
// suite it never saw (perturbationSuite(n, 1)).
//
// The speed is pinned by the gait: the keyframes searched at alpha 2.5 drop
// above it whatever the kicks and smoothing, so the keyframes can be freed
// and the speed-up raised in stages (speed_curriculum.hpp), each stage's
// alpha the floor of its search, each starting from the last kept stage.
// The loop blend is prepare's, in the played tape's seconds: its default
// 0.3 s replaces a tenth of a 3 s cycle by a straight line, a third of a 1 s
// one. Non-RT host code; one thread.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "skillsynth/host/physics/keyframe_tape.hpp"
#include "skillsynth/host/physics/speed_curriculum.hpp"
#include "skillsynth/host/physics/suite_search.hpp"
#include "skillsynth/host/recording.hpp"

namespace skillsynth::host::physics {

/// The prepared tape's free parameters, decoded.
struct ImproveParams {
  double alpha = 1.0;
  Eigen::VectorXd kick_amplitude_rad;  ///< 4
  Eigen::VectorXd kick_instant;        ///< 4, of the period
  double sigma2_s2 = 0.1;
  double kernels_per_s = 8.0;
  double loop_blend_s = 0.3;
  bool free_keyframes = false;  ///< x carries the keyframes' timing and angles
};

struct ImproveLayout {
  static constexpr int kAlpha = 0;
  static constexpr int kKickAmplitude = 1;  ///< 4 of them
  static constexpr int kKickInstant = 5;    ///< 4 of them
  static constexpr int kSigma2 = 9;
  static constexpr int kKernels = 10;
  static constexpr int kLoopBlend = 11;
  static constexpr int kDimension = 12;
  /// With free keyframes: the keyframe parameters before the kicks
  /// (KeyframeLayout's timing shifts and angles, in its order) follow.
  static constexpr int kKeyframeBase = 12;
  static constexpr int kFreeKeyframes = (kKeyframes - 1) + kKeyframes * kFingerActuators;
  static constexpr int kDimensionWithKeyframes = kDimension + kFreeKeyframes;
};

/// x of a keyframe tape's parameters prepared with prepare's defaults at
/// `alpha`; with `free_keyframes` the keyframes' timing and angles too.
[[nodiscard]] Eigen::VectorXd improveStart(const Eigen::VectorXd& keyframes, double alpha,
                                           bool free_keyframes = false);
/// Throws std::invalid_argument for a size that is neither layout's.
[[nodiscard]] ImproveParams decodeImprove(const Eigen::VectorXd& x);
/// The box: alpha 1..max_alpha, kicks within keyframe_tape.hpp's bounds,
/// sigma^2 0.02..0.5 s^2, 4..16 kernels per second, loop blend 0..0.5 s.
void improveBounds(double max_alpha, Eigen::VectorXd& lower, Eigen::VectorXd& upper);
/// The same box with the keyframes' timing and angles (keyframeBounds of
/// `robot`) after it.
void improveBoundsWithKeyframes(double max_alpha, const hal::RobotConfig& robot,
                                Eigen::VectorXd& lower, Eigen::VectorXd& upper);
/// The keyframe parameters x plays: `keyframes` with x's kicks and, when x
/// carries them, x's timing and angles.
[[nodiscard]] Eigen::VectorXd improvedKeyframes(const Eigen::VectorXd& keyframes,
                                                const Eigen::VectorXd& x);

/// x with the kick amplitudes and instants of `keyframes` (the tape's own):
/// what a search without kicks plays, whatever its draws carry there.
[[nodiscard]] Eigen::VectorXd withTapeKicks(const Eigen::VectorXd& keyframes,
                                            const Eigen::VectorXd& x);

/// The keyframe tape with x's kicks (one period `period_s`, 30 Hz) and x's
/// preparation in its comments (improved_preparation.hpp: what swap-bench
/// --improved plays), and the prepare options of x (smoothing + kicks,
/// looped, sped up). `kicks` false (swap-improve --no-kicks): prepared
/// without kicks, and the keyframes' own kicks in the tape (withTapeKicks),
/// not x's. `lead_in`: the playback's soft start the tape was searched and
/// judged with, written into its line (none: the line as before).
[[nodiscard]] Recording improvedKeyframeTape(const Eigen::VectorXd& keyframes,
                                             const Eigen::VectorXd& x, double period_s,
                                             const hal::RobotConfig& robot, bool kicks = true,
                                             const PlaybackLeadIn& lead_in = {});
[[nodiscard]] traj::PrepareOptions improvedPrepareOptions(const Eigen::VectorXd& x,
                                                          bool kicks = true);

/// The tape x plays (empty when prepare refuses it); `kicks` as
/// improvedKeyframeTape's.
[[nodiscard]] ActuatorTape improvedTape(const BenchModel& model, const Eigen::VectorXd& keyframes,
                                        const Eigen::VectorXd& x, double period_s,
                                        bool kicks = true);

/// A run without a drop needs this share of the swaps its tape implies (one
/// per loop) to be scored on its pace alone: half, as a clean run needs half
/// the nominal run's swaps (requiredSwaps).
inline constexpr double kImprovePaceShare = 0.5;
/// What a run that keeps its balls and never swaps scores more than one at
/// the pace: below a drop's 10, so no drop still outweighs any pace, and far
/// above a fast candidate that drops once in four runs (about 0).
inline constexpr double kImproveStallScore = 8.0;

/// How far a run without a drop falls short of kImprovePaceShare of the
/// swaps one per `tape_period_s` implies in `run_s`: 0 (enough) .. 1 (none),
/// the larger of the whole run's and its second half's, so a run that swaps
/// fast and then holds the balls still falls short too. 0 when either time
/// is not positive.
[[nodiscard]] double improveSwapShortfall(const SwapCount& count, double run_s,
                                          double tape_period_s);

/// One run's score (smaller is better): minus swaps per minute / 10, plus
/// kImproveStallScore times improveSwapShortfall (a run that swaps too
/// little fails in part: before this, holding the balls still scored 0 and
/// beat swapping 49 a minute in three runs with a drop in the fourth, and
/// the search's mean drifted there); a drop scores 10 plus 5 times the share
/// of the run it cut short (a drop outweighs any pace and any shortfall), a
/// fault or divergence 15. `tape_period_s`: one loop of the tape played.
[[nodiscard]] double improveRunScore(const SwapCount& count, const RunResult& run, double run_s,
                                     double tape_period_s);

struct SwapImproveOptions {
  SuiteSearchOptions search;  ///< x0 and the box filled by improveSkill when empty
  double period_s = 7.5;      ///< the keyframe tape's
  double max_alpha = 12.0;
  std::vector<Perturbation> holdout;  ///< judged once, after the search
  int holdout_seeds = 2;
  double holdout_s = 60.0;
  /// The speed curriculum's planned speed-ups (empty: one search, alpha free
  /// in the box). Each stage searches search.budget / stages evaluations
  /// (stage_budget when > 0) with its alpha as the floor, until the budget
  /// is spent or the curriculum ends.
  std::vector<double> stages;
  long stage_budget = 0;
  /// A stage is kept with the start's validated clean runs less this, at
  /// least one.
  int stage_slack = 1;
  int stage_retries = 1;  ///< SpeedCurriculum's retries
  /// false: every candidate prepared without kicks (swap-bench's
  /// speedup_A_no_kicks condition), the kicks neither superimposed nor
  /// searched: x's kick entries are not played (withTapeKicks) and have no
  /// box, so their draws cost nothing; the result carries the tape's own.
  bool kicks = true;
};

struct SwapImproveResult {
  SuiteSearchResult search;
  ImproveParams best;
  SuiteValidation start;                ///< the start on the held-out suite
  SuiteValidation start_training;       ///< the start validated (stages only)
  std::vector<CurriculumStage> stages;  ///< in the order run
  SuiteValidation holdout;              ///< the best on the held-out suite
  Recording prepared;                   ///< the improved tape as played (prepare's output)
  Recording keyframe_tape;  ///< the improved keyframe tape before prepare (its parameters in it)
  double holdout_wall_s = 0.0;
  double holdout_simulated_s = 0.0;
};

/// Throws std::invalid_argument as searchOverSuite or for keyframes of the
/// wrong size. `stage_done` is called after each curriculum stage with the
/// stage and the best point kept so far (so a caller can save it).
[[nodiscard]] SwapImproveResult improveSkill(
    const BenchModel& model, const Eigen::VectorXd& keyframes, const SwapImproveOptions& options,
    const std::function<void(const SuiteSearchProgress&)>& progress = {},
    const std::function<void(const CurriculumStage&, const Eigen::VectorXd&)>& stage_done = {});

}  // namespace skillsynth::host::physics
