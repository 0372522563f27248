#pragma once
// `prepare` (issue 5, issue 9): a recorded operator performance becomes a
// smooth, faster, optionally looped trajectory that still carries the kicks.
//
//   0. with from/to, keep the samples with from <= t <= to
//   1. crop the trailing idle part                      (idle_crop.hpp)
//   2. find the kicks on the raw tape, per tape cycle   (kicks.hpp)
//   3. take the kicks' increments out of the tape and fit N Gaussians to the
//      rest, W = pinv(K) A, N from a kernel density    (gaussian_fit.hpp)
//   4. sample theta~(alpha s_m) at s_m = m / rate, s_m <= T / alpha
//   5. add each kick's increment back on the smooth curve, in time: its rise
//      starts at the output sample nearest t_start / alpha and keeps the
//      recorded duration and amplitude whatever the rate and alpha
//   6. with `loop`, blend the smooth part of the last `loop_blend_s` linearly
//      into the first sample; kicks in the window ride on the blend
//
// Everything is in rad; the caller converts at the edges. Non-RT only.

#include <Eigen/Core>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "skillsynth/host/traj/gaussian_fit.hpp"
#include "skillsynth/host/traj/kicks.hpp"
#include "skillsynth/host/traj/tape_cycle.hpp"

namespace skillsynth::host::traj {

inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;

/// The study's kernel density: N = 60 Gaussians on its 7.5 s swap.
inline constexpr double kStudyKernelsPerS = 60.0 / 7.5;

/// Bounds of the options (issue 9): beyond them the output or the fit would
/// exhaust memory long before it meant anything.
inline constexpr double kMinSpeedup = 0.05;
inline constexpr double kMaxSpeedup = 20.0;
inline constexpr double kMaxRateHz = 10000.0;       ///< output and cycle rate
inline constexpr Eigen::Index kMaxKernels = 10000;  ///< N
inline constexpr double kMaxKernelsPerS = 1000.0;
inline constexpr double kMaxSigma2S2 = 100.0;
inline constexpr Eigen::Index kMaxOutputSamples = 10'000'000;
/// Largest fit design matrix, samples x kernels (8 bytes each: 800 MB).
inline constexpr double kMaxDesignEntries = 1e8;

/// The options of `skillsynth prepare`, defaults from the study.
struct PrepareOptions {
  double idle_threshold_rad = 0.2 * kRadPerDeg;  ///< --idle-threshold-deg, per cycle
  double kick_threshold_rad = 4.5 * kRadPerDeg;  ///< --kick-threshold-deg, per cycle
  double cycle_rate_hz = kStudyCycleRateHz;      ///< --cycle-rate: thresholds per cycle of it
  double kernels_per_s = kStudyKernelsPerS;      ///< --kernels-per-s: N = round(density T)
  Eigen::Index kernels = 0;                      ///< --kernels: N itself; 0: from the density
  double sigma2_s2 = 0.1;                        ///< --sigma2, seconds squared
  double speedup = 1.0;                          ///< --speedup, alpha
  double output_rate_hz = 0.0;                   ///< --rate; 0: the input rate
  std::optional<double> from_s;                  ///< --from, in the recording's time
  std::optional<double> to_s;                    ///< --to
  bool loop = false;                             ///< --loop
  double loop_blend_s = 0.3;                     ///< --loop-blend
  bool kicks = true;                             ///< false: --no-kicks
  bool smooth = true;  ///< false: --no-smooth (the raw tape, linearly interpolated)
};

/// A kick and where its rise went in the output (step 5).
struct PlacedKick {
  Kick kick;             ///< samples are the input's (before the from/to cut and the crop)
  double start_s = 0.0;  ///< output time the rise starts
  Eigen::Index output_sample = 0;  ///< first output sample with the whole amplitude;
                                   ///< may be past the last output sample
};

struct PreparedTrajectory {
  double input_rate_hz = 0.0;
  double output_rate_hz = 0.0;
  Eigen::Index first_sample = 0;   ///< input sample the from/to cut starts at
  Eigen::Index kept_samples = 0;   ///< input samples left after the cut and the crop
  double duration_s = 0.0;         ///< T, after the cut and the crop
  Eigen::VectorXd t_s;             ///< output times s_m = m / rate
  Eigen::MatrixXd values_rad;      ///< output, samples x joints
  std::vector<PlacedKick> kicks;   ///< every kick found (also with kicks = false)
  std::optional<GaussianFit> fit;  ///< absent with smooth = false
  /// Per joint, theta~(t_i) - theta(t_i) with the kicks' increments out of
  /// theta: what the smoothing itself changes; 0 unsmoothed.
  Eigen::VectorXd rms_residual_rad;
  Eigen::VectorXd max_residual_rad;
  /// Per joint, largest change per cycle (cycle_rate_hz) of the cut and cropped input.
  Eigen::VectorXd max_change_before_rad;
  /// Per joint, largest change per cycle of the output, including the wrap
  /// from the last sample back to the first when looped.
  Eigen::VectorXd max_change_after_rad;
  Eigen::Index loop_window_start = -1;  ///< first sample of the blend window; -1 unlooped
  /// Where the method is out of its valid range (kernel spacing, fit residual,
  /// the smoothing making steps of kick size); the output is still written.
  std::vector<std::string> warnings;

  /// Time of the last output sample, seconds.
  [[nodiscard]] double outputDurationS() const {
    return t_s.size() > 0 ? t_s[t_s.size() - 1] : 0.0;
  }
};

/// Bad input for `prepare` (too short, an option out of range). `sample` is
/// the input sample the problem is about, or -1 when none.
class PrepareError : public std::invalid_argument {
 public:
  PrepareError(const std::string& what, Eigen::Index sample = -1)
      : std::invalid_argument(what), sample_(sample) {}
  [[nodiscard]] Eigen::Index sample() const { return sample_; }

 private:
  Eigen::Index sample_;
};

/// Runs steps 0-6 on samples at a uniform rate (checked by the caller, see
/// uniform_rate.hpp): t_s (times, seconds; the first kept sample is taken as
/// the origin) and values_rad (samples x joints). Throws PrepareError for
/// options out of range or bounds, fewer than two samples left after the cut
/// and the crop, a loop blend not shorter than the output, or a fit too large
/// (the message gives the numbers).
[[nodiscard]] PreparedTrajectory prepareTrajectory(const Eigen::VectorXd& t_s,
                                                   const Eigen::MatrixXd& values_rad,
                                                   const PrepareOptions& options);

}  // namespace skillsynth::host::traj
