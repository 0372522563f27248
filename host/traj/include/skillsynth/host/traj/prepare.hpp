#pragma once
// `prepare` (issue 5): a recorded operator performance becomes a smooth,
// faster, optionally looped trajectory that still carries the kicks.
//
//   1. crop the trailing idle part                      (idle_crop.hpp)
//   2. find the kicks on the raw tape                   (kicks.hpp)
//   3. fit N Gaussians, W = pinv(K) A                   (gaussian_fit.hpp)
//   4. sample theta~(alpha s_m) at s_m = m / rate, s_m <= T / alpha
//   5. write each kick's three recorded values, for its joint only, to output
//      samples m-1, m, m+1 with m = floor(t_i rate / alpha + 0.5), in order of i
//   6. with `loop`, blend the last `loop_blend_s` linearly into the first sample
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

namespace skillsynth::host::traj {

inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;

/// The options of `skillsynth prepare`, defaults from the study.
struct PrepareOptions {
  double idle_threshold_rad = 0.2 * kRadPerDeg;  ///< --idle-threshold-deg
  double kick_threshold_rad = 4.5 * kRadPerDeg;  ///< --kick-threshold-deg
  Eigen::Index kernels = 60;                     ///< --kernels, N
  double sigma2_s2 = 0.1;                        ///< --sigma2, seconds squared
  double speedup = 1.0;                          ///< --speedup, alpha
  double output_rate_hz = 0.0;                   ///< --rate; 0: the input rate
  bool loop = false;                             ///< --loop
  double loop_blend_s = 0.3;                     ///< --loop-blend
  bool kicks = true;                             ///< false: --no-kicks
  bool smooth = true;  ///< false: --no-smooth (the raw tape, linearly interpolated)
};

/// A kick and the output sample it was written to (step 5).
struct PlacedKick {
  Kick kick;
  Eigen::Index output_sample = 0;  ///< m; may be one past the last output sample
};

struct PreparedTrajectory {
  double input_rate_hz = 0.0;
  double output_rate_hz = 0.0;
  Eigen::Index kept_samples = 0;     ///< input samples left after the crop
  double duration_s = 0.0;           ///< T, after the crop
  Eigen::VectorXd t_s;               ///< output times s_m = m / rate
  Eigen::MatrixXd values_rad;        ///< output, samples x joints
  std::vector<PlacedKick> kicks;     ///< every kick found (also with kicks = false)
  std::optional<GaussianFit> fit;    ///< absent with smooth = false
  Eigen::VectorXd rms_residual_rad;  ///< per joint, theta~(t_i) - theta(t_i); 0 unsmoothed
  Eigen::VectorXd
      max_change_before_rad;  ///< per joint, largest per-sample change of the cropped input
  /// Per joint, largest per-sample change of the output, including the step
  /// from the last sample back to the first when looped.
  Eigen::VectorXd max_change_after_rad;
  Eigen::Index loop_window_start = -1;  ///< first sample of the blend window; -1 unlooped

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

/// Runs steps 1-6 on samples at a uniform rate (checked by the caller, see
/// uniform_rate.hpp): t_s (times, seconds, t_0 taken as the origin) and
/// values_rad (samples x joints). Throws PrepareError for options out of
/// range, fewer than two samples left after the crop, or a loop blend not
/// shorter than the output.
[[nodiscard]] PreparedTrajectory prepareTrajectory(const Eigen::VectorXd& t_s,
                                                   const Eigen::MatrixXd& values_rad,
                                                   const PrepareOptions& options);

}  // namespace skillsynth::host::traj
