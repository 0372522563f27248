#include "skillsynth/host/physics/swap_improve.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "skillsynth/host/physics/improved_preparation.hpp"
#include "skillsynth/host/physics/keyframe_tape.hpp"
#include "skillsynth/host/traj/prepare_recording.hpp"

namespace skillsynth::host::physics {
namespace {

// The box of entries a search draws but does not play (the kicks without
// kicks): CMA-ES's steps of sigma0 < 1 never reach it.
constexpr double kUnplayedBound = 1e6;

}  // namespace

Eigen::VectorXd improveStart(const Eigen::VectorXd& keyframes, double alpha, bool free_keyframes) {
  if (keyframes.size() != KeyframeLayout::dimension()) {
    throw std::invalid_argument("swap-improve: " + std::to_string(keyframes.size()) +
                                " keyframe parameters, a keyframe tape has " +
                                std::to_string(KeyframeLayout::dimension()));
  }
  Eigen::VectorXd x(free_keyframes ? ImproveLayout::kDimensionWithKeyframes
                                   : ImproveLayout::kDimension);
  x[ImproveLayout::kAlpha] = std::log2(alpha);
  for (int j = 0; j < kKicks; ++j) {
    x[ImproveLayout::kKickAmplitude + j] = keyframes[KeyframeLayout::kickAmplitude(j)];
    x[ImproveLayout::kKickInstant + j] = keyframes[KeyframeLayout::kickInstant(j)];
  }
  const traj::PrepareOptions defaults;
  x[ImproveLayout::kSigma2] = defaults.sigma2_s2;
  x[ImproveLayout::kKernels] = defaults.kernels_per_s;
  x[ImproveLayout::kLoopBlend] = defaults.loop_blend_s;
  if (free_keyframes) {
    x.segment(ImproveLayout::kKeyframeBase, ImproveLayout::kFreeKeyframes) =
        keyframes.head(ImproveLayout::kFreeKeyframes);
  }
  return x;
}

ImproveParams decodeImprove(const Eigen::VectorXd& x) {
  if (x.size() != ImproveLayout::kDimension && x.size() != ImproveLayout::kDimensionWithKeyframes) {
    throw std::invalid_argument("swap-improve: expected " +
                                std::to_string(ImproveLayout::kDimension) + " or " +
                                std::to_string(ImproveLayout::kDimensionWithKeyframes) +
                                " parameters, got " + std::to_string(x.size()));
  }
  ImproveParams p;
  p.alpha = std::exp2(x[ImproveLayout::kAlpha]);
  p.kick_amplitude_rad = x.segment(ImproveLayout::kKickAmplitude, kKicks);
  p.kick_instant = x.segment(ImproveLayout::kKickInstant, kKicks);
  p.sigma2_s2 = x[ImproveLayout::kSigma2];
  p.kernels_per_s = x[ImproveLayout::kKernels];
  p.loop_blend_s = x[ImproveLayout::kLoopBlend];
  p.free_keyframes = x.size() == ImproveLayout::kDimensionWithKeyframes;
  return p;
}

void improveBounds(double max_alpha, Eigen::VectorXd& lower, Eigen::VectorXd& upper) {
  lower.resize(ImproveLayout::kDimension);
  upper.resize(ImproveLayout::kDimension);
  lower[ImproveLayout::kAlpha] = 0.0;
  upper[ImproveLayout::kAlpha] = std::log2(std::max(1.0, max_alpha));
  for (int j = 0; j < kKicks; ++j) {
    lower[ImproveLayout::kKickAmplitude + j] = -kMaxKickRad;
    upper[ImproveLayout::kKickAmplitude + j] = kMaxKickRad;
    lower[ImproveLayout::kKickInstant + j] = 0.0;
    upper[ImproveLayout::kKickInstant + j] = 0.999;
  }
  lower[ImproveLayout::kSigma2] = 0.02;
  upper[ImproveLayout::kSigma2] = 0.5;
  lower[ImproveLayout::kKernels] = 4.0;
  upper[ImproveLayout::kKernels] = 16.0;
  lower[ImproveLayout::kLoopBlend] = 0.0;
  upper[ImproveLayout::kLoopBlend] = 0.5;
}

void improveBoundsWithKeyframes(double max_alpha, const hal::RobotConfig& robot,
                                Eigen::VectorXd& lower, Eigen::VectorXd& upper) {
  Eigen::VectorXd l;
  Eigen::VectorXd u;
  improveBounds(max_alpha, l, u);
  Eigen::VectorXd kl;
  Eigen::VectorXd ku;
  keyframeBounds(robot, kl, ku);
  lower.resize(ImproveLayout::kDimensionWithKeyframes);
  upper.resize(ImproveLayout::kDimensionWithKeyframes);
  lower << l, kl.head(ImproveLayout::kFreeKeyframes);
  upper << u, ku.head(ImproveLayout::kFreeKeyframes);
}

Eigen::VectorXd improvedKeyframes(const Eigen::VectorXd& keyframes, const Eigen::VectorXd& x) {
  const ImproveParams p = decodeImprove(x);
  Eigen::VectorXd k = keyframes;
  if (p.free_keyframes) {
    k.head(ImproveLayout::kFreeKeyframes) =
        x.segment(ImproveLayout::kKeyframeBase, ImproveLayout::kFreeKeyframes);
  }
  for (int j = 0; j < kKicks; ++j) {
    k[KeyframeLayout::kickAmplitude(j)] = p.kick_amplitude_rad[j];
    k[KeyframeLayout::kickInstant(j)] = p.kick_instant[j];
  }
  return k;
}

Eigen::VectorXd withTapeKicks(const Eigen::VectorXd& keyframes, const Eigen::VectorXd& x) {
  Eigen::VectorXd out = x;
  for (int j = 0; j < kKicks; ++j) {
    out[ImproveLayout::kKickAmplitude + j] = keyframes[KeyframeLayout::kickAmplitude(j)];
    out[ImproveLayout::kKickInstant + j] = keyframes[KeyframeLayout::kickInstant(j)];
  }
  return out;
}

Recording improvedKeyframeTape(const Eigen::VectorXd& keyframes, const Eigen::VectorXd& x_in,
                               double period_s, const hal::RobotConfig& robot, bool kicks,
                               const PlaybackLeadIn& lead_in) {
  // Without kicks the tape keeps its own: prepare then smooths their pulses
  // with the rest of the tape (not superimposed), so the start is the tape
  // swap-bench --ablate-kicks measured, and zeroing them would be another
  // gait. swap-improve draws x's kick entries all the same; they are not
  // played.
  const Eigen::VectorXd x = kicks ? x_in : withTapeKicks(keyframes, x_in);
  Recording rec = keyframeTape(improvedKeyframes(keyframes, x), period_s, robot,
                               "improved by skillsynth swap-improve");
  // The preparation in full (swap-bench --improved plays it), the kicks for
  // the reader: they are in the keyframes already.
  const ImproveParams p = decodeImprove(x);
  std::ostringstream note;
  note.precision(6);
  note << improvedPreparationComment(improvedPrepareOptions(x, kicks), lead_in)
       << ", kicks (rad @ period share)";
  for (int j = 0; j < kKicks; ++j) {
    note << " " << p.kick_amplitude_rad[j] << "@" << p.kick_instant[j];
  }
  rec.comments.push_back(note.str());
  return rec;
}

traj::PrepareOptions improvedPrepareOptions(const Eigen::VectorXd& x, bool kicks) {
  const ImproveParams p = decodeImprove(x);
  traj::PrepareOptions o;
  o.loop = true;
  o.kicks = kicks;
  o.speedup = p.alpha;
  o.sigma2_s2 = p.sigma2_s2;
  o.kernels_per_s = p.kernels_per_s;
  o.loop_blend_s = p.loop_blend_s;
  return o;
}

ActuatorTape improvedTape(const BenchModel& model, const Eigen::VectorXd& keyframes,
                          const Eigen::VectorXd& x, double period_s, bool kicks) {
  try {
    const Recording rec = improvedKeyframeTape(keyframes, x, period_s, model.robot, kicks);
    return prepareForBench(rec, "swap-improve candidate",
                           TapeCondition{"improved", improvedPrepareOptions(x, kicks)},
                           model.robot);
  } catch (const std::exception&) {
    return {};
  }
}

double improveSwapShortfall(const SwapCount& count, double run_s, double tape_period_s) {
  if (run_s <= 0.0 || tape_period_s <= 0.0) {
    return 0.0;
  }
  const auto shortfall = [&](int swaps, double span_s) {
    const double needed = kImprovePaceShare * span_s / tape_period_s;
    return std::clamp(1.0 - swaps / needed, 0.0, 1.0);
  };
  const auto late = std::count_if(count.events.begin(), count.events.end(),
                                  [&](const SwapEvent& e) { return e.t_s >= 0.5 * run_s; });
  return std::max(shortfall(count.swaps, run_s), shortfall(static_cast<int>(late), 0.5 * run_s));
}

double improveRunScore(const SwapCount& count, const RunResult& run, double run_s,
                       double tape_period_s) {
  double f = -count.swaps_per_minute / 10.0 +
             kImproveStallScore * improveSwapShortfall(count, run_s, tape_period_s);
  if (count.dropped) {
    const double cut = run_s > 0.0 ? std::clamp(1.0 - count.drop_t_s / run_s, 0.0, 1.0) : 1.0;
    f = 10.0 + 5.0 * cut;  // pace before a drop is worth nothing
  }
  if (run.fault != "none" || run.diverged) {
    f = 15.0;
  }
  return f;
}

SwapImproveResult improveSkill(
    const BenchModel& model, const Eigen::VectorXd& keyframes, const SwapImproveOptions& options,
    const std::function<void(const SuiteSearchProgress&)>& progress,
    const std::function<void(const CurriculumStage&, const Eigen::VectorXd&)>& stage_done) {
  SuiteSearchOptions o = options.search;
  if (o.x0.size() == 0) {
    o.x0 = improveStart(keyframes, 1.0);
  }
  if (o.lower.size() == 0) {
    if (o.x0.size() == ImproveLayout::kDimensionWithKeyframes) {
      improveBoundsWithKeyframes(options.max_alpha, model.robot, o.lower, o.upper);
    } else {
      improveBounds(options.max_alpha, o.lower, o.upper);
    }
  }
  if (!options.kicks) {
    // Not played, so boxed far beyond any draw: inside the kicks' box a draw
    // could pay the search's box penalty for entries that change nothing.
    o.x0 = withTapeKicks(keyframes, o.x0);
    for (int j = 0; j < kKicks; ++j) {
      for (const int i : {ImproveLayout::kKickAmplitude + j, ImproveLayout::kKickInstant + j}) {
        o.lower[i] = -kUnplayedBound;
        o.upper[i] = kUnplayedBound;
      }
    }
  }
  const Eigen::VectorXd x0 = o.x0.cwiseMax(o.lower).cwiseMin(o.upper);
  SuiteSearchProblem problem;
  problem.tape = [&](const Eigen::VectorXd& x) {
    return improvedTape(model, keyframes, x, options.period_s, options.kicks);
  };
  problem.run_score = improveRunScore;
  SwapImproveResult result;
  if (options.stages.empty()) {
    result.search = searchOverSuite(model, o, problem, progress);
  } else {
    // The curriculum: every stage is the same search with the stage's alpha
    // as the floor of the box, from the last kept stage's best point.
    SuiteSearchResult& total = result.search;
    const auto wall0 = std::chrono::steady_clock::now();
    result.start_training = validateOnSuite(model, problem.tape(x0), o.suite, o.validate_seeds,
                                            o.validate_s, &total.simulated_s, o.run_base);
    total.best_x = x0;
    total.best = result.start_training;
    SpeedCurriculum curriculum(decodeImprove(x0).alpha, options.stages,
                               std::max(1, result.start_training.clean_runs - options.stage_slack),
                               options.stage_retries);
    const long stage_budget =
        options.stage_budget > 0 ? options.stage_budget
                                 : options.search.budget / static_cast<long>(options.stages.size());
    std::uint64_t stage_seed = o.seed;
    for (std::optional<double> alpha = curriculum.next();
         alpha && total.evaluations + stage_budget <= options.search.budget;
         alpha = curriculum.next()) {
      SuiteSearchOptions so = o;
      so.seed = stage_seed++;
      so.budget = stage_budget;
      so.x0 = total.best_x;
      so.x0[ImproveLayout::kAlpha] = std::max(so.x0[ImproveLayout::kAlpha], std::log2(*alpha));
      so.lower[ImproveLayout::kAlpha] =
          std::min(std::log2(*alpha), so.upper[ImproveLayout::kAlpha]);
      const SuiteSearchResult r = searchOverSuite(model, so, problem, progress);
      total.evaluations += r.evaluations;
      total.generations += r.generations;
      total.simulated_s += r.simulated_s;
      CurriculumStage stage;
      stage.clean_runs = r.best.clean_runs;
      stage.runs = r.best.runs;
      stage.swaps_per_minute = r.best.swaps_per_minute;
      stage.reached_alpha = decodeImprove(r.best_x).alpha;
      if (curriculum.report(stage)) {
        total.best_x = r.best_x;
        total.best = r.best;
      }
      if (stage_done) {
        stage_done(curriculum.stages().back(), total.best_x);
      }
    }
    result.stages = curriculum.stages();
    total.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  }
  if (!options.kicks) {
    result.search.best_x = withTapeKicks(keyframes, result.search.best_x);
  }
  result.best = decodeImprove(result.search.best_x);
  const auto wall0 = std::chrono::steady_clock::now();
  if (!options.holdout.empty()) {
    result.start = validateOnSuite(model, problem.tape(x0), options.holdout, options.holdout_seeds,
                                   options.holdout_s, &result.holdout_simulated_s, o.run_base);
    // The judgement of a tape alone (--budget 0, or nothing better found):
    // the same point, the same runs; played once (the runs are deterministic).
    result.holdout =
        result.search.best_x == x0
            ? result.start
            : validateOnSuite(model, problem.tape(result.search.best_x), options.holdout,
                              options.holdout_seeds, options.holdout_s, &result.holdout_simulated_s,
                              o.run_base);
  }
  result.holdout_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  result.keyframe_tape = improvedKeyframeTape(keyframes, result.search.best_x, options.period_s,
                                              model.robot, options.kicks, o.run_base.lead_in);
  result.prepared =
      traj::prepareRecording(result.keyframe_tape, "swap-improve result",
                             improvedPrepareOptions(result.search.best_x, options.kicks), false)
          .output;
  return result;
}

}  // namespace skillsynth::host::physics
