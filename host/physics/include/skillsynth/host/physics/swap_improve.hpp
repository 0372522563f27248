#pragma once
// `swap-improve`: the robot improves its own skill (issue 16, beyond the
// study). CMA-ES (suite_search.hpp's loop) over the free parameters of the
// prepared tape, the keyframes kept as the search found them:
//   x = [log2 alpha] [4 kick amplitudes, rad] [4 kick instants, of the period]
//       [sigma^2 of the smoothing kernels, s^2] [kernels per second]
// maximising swaps per minute with no drop over a randomisation suite (many
// conditions and seeds: the system is chaotic), then judged once on a second
// suite it never saw (perturbationSuite(n, 1)). Non-RT host code; one thread.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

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
};

struct ImproveLayout {
  static constexpr int kAlpha = 0;
  static constexpr int kKickAmplitude = 1;  ///< 4 of them
  static constexpr int kKickInstant = 5;    ///< 4 of them
  static constexpr int kSigma2 = 9;
  static constexpr int kKernels = 10;
  static constexpr int kDimension = 11;
};

/// x of a keyframe tape's parameters prepared with prepare's defaults at `alpha`.
[[nodiscard]] Eigen::VectorXd improveStart(const Eigen::VectorXd& keyframes, double alpha);
[[nodiscard]] ImproveParams decodeImprove(const Eigen::VectorXd& x);
/// The box: alpha 1..max_alpha, kicks within keyframe_tape.hpp's bounds,
/// sigma^2 0.02..0.5 s^2, 4..16 kernels per second.
void improveBounds(double max_alpha, Eigen::VectorXd& lower, Eigen::VectorXd& upper);

/// The keyframe tape with x's kicks (one period `period_s`, 30 Hz), and the
/// prepare options of x (smoothing + kicks, looped, sped up).
[[nodiscard]] Recording improvedKeyframeTape(const Eigen::VectorXd& keyframes,
                                             const Eigen::VectorXd& x, double period_s,
                                             const hal::RobotConfig& robot);
[[nodiscard]] traj::PrepareOptions improvedPrepareOptions(const Eigen::VectorXd& x);

/// The tape x plays (empty when prepare refuses it).
[[nodiscard]] ActuatorTape improvedTape(const BenchModel& model, const Eigen::VectorXd& keyframes,
                                        const Eigen::VectorXd& x, double period_s);

/// One run's score (smaller is better): minus swaps per minute / 10; a drop
/// adds 10 plus 5 times the share of the run it cut short (a drop outweighs
/// any pace), a fault or divergence 15.
[[nodiscard]] double improveRunScore(const SwapCount& count, const RunResult& run, double run_s);

struct SwapImproveOptions {
  SuiteSearchOptions search;  ///< x0 and the box filled by improveSkill when empty
  double period_s = 7.5;      ///< the keyframe tape's
  double max_alpha = 12.0;
  std::vector<Perturbation> holdout;  ///< judged once, after the search
  int holdout_seeds = 2;
  double holdout_s = 60.0;
};

struct SwapImproveResult {
  SuiteSearchResult search;
  ImproveParams best;
  SuiteValidation start;    ///< the start on the held-out suite
  SuiteValidation holdout;  ///< the best on the held-out suite
  Recording prepared;       ///< the improved tape as played (prepare's output)
  double holdout_wall_s = 0.0;
  double holdout_simulated_s = 0.0;
};

/// Throws std::invalid_argument as searchOverSuite or for keyframes of the
/// wrong size.
[[nodiscard]] SwapImproveResult improveSkill(
    const BenchModel& model, const Eigen::VectorXd& keyframes, const SwapImproveOptions& options,
    const std::function<void(const SuiteSearchProgress&)>& progress = {});

}  // namespace skillsynth::host::physics
