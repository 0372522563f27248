#pragma once
// Velocity-based multiple change-point inference (vMCI; L. Senger, M.
// Schroeer, J. H. Metzen, E. A. Kirchner, "Velocity-Based Multiple
// Change-Point Inference for Unsupervised Segmentation of Human Movement
// Behavior", ICPR 2014), following its reference implementation
// dfki-ric/vMCI_segmentation (BSD-3; read, not copied) so that both give the
// same change points:
//  - each segment is explained by two independent Bayesian linear
//    regressions (segment_evidence.hpp): the positions by an AR(1) model
//    (y_i = y_(i-1) beta; before the first sample y_0 stands in), the speed by
//    a bell: one Gaussian RBF at one of 3 centres spread over the segment,
//    width a quarter of the segment, plus a constant; a bell whose RBF weight
//    comes out negative (a valley) gets probability 0;
//  - a geometric prior on segment length with p = 1/T, a uniform prior over
//    the 3 models;
//  - online Viterbi over change-point particles (Fearnhead and Liu 2007):
//    at every sample one particle per model starts, carrying the best
//    posterior so far; past N particles, stratified rejection control keeps
//    those of normalised weight >= alpha and resamples the rest with one
//    uniform draw (Carpenter et al. 1999).
// At time t a particle started at j scores samples j..t-1 (the reference's
// one-sample lag, kept). Input: positions and speed after
// normalizeDifferences. Non-RT host code.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "skillsynth/host/learn/segment_evidence.hpp"

namespace skillsynth::host::learn {

/// Defaults of the reference (vmci.py: VMCI.__init__, VMCI.segment, _calc_*).
inline constexpr int kVmciMaxParticles = 100;             ///< N
inline constexpr double kVmciRejectionThreshold = 1e-20;  ///< SRC alpha
inline constexpr int kVmciBellCentres = 3;                ///< rbfv model order
inline constexpr double kVmciArWeightStd = 10.0;          ///< delta of the AR basis
inline constexpr double kVmciGammaJitter = 1e-5;          ///< added to a singular Gamma
inline constexpr int kVmciNuExtra = 2;                    ///< nu = d + 2 (and 1 + 2 for speed)

struct VmciOptions {
  int max_particles = kVmciMaxParticles;
  double rejection_threshold = kVmciRejectionThreshold;
  std::uint32_t seed = 0;  ///< of the resampling draws (numpy RandomState(seed))
  /// Called after each sample with (samples done, total); may be empty.
  std::function<void(int, int)> progress;
};

struct VmciResult {
  std::vector<int> change_points;  ///< ascending sample indices, first 0 (or 1), last T-1
  int most_particles = 0;          ///< largest particle count after filtering
  int filter_runs = 0;
};

/// `position` samples x d, `speed` and `t_s` of the same length (>= 2).
/// Throws InputError for mismatched sizes, std::runtime_error when the
/// regression breaks down numerically (as the reference does).
[[nodiscard]] VmciResult segmentVmci(const Eigen::MatrixXd& position, const Eigen::VectorXd& speed,
                                     const std::vector<double>& t_s,
                                     const VmciOptions& options = {});

/// The speed model's statistics of samples x[first..last] against the bell
/// with centre index `centre` (1..kVmciBellCentres), exposed for tests:
/// rows of H are [exp(-(c - x)^2 / r^2), 1].
[[nodiscard]] Eigen::MatrixXd bellDesign(const std::vector<double>& t_s, int first, int last,
                                         int centre);

/// ln P of speed[first..last] under the bell model with that centre, or
/// -infinity when the RBF weight is negative (not bell-shaped).
[[nodiscard]] double bellLogEvidence(const RegressionPrior& prior, const std::vector<double>& t_s,
                                     const Eigen::VectorXd& speed, int first, int last, int centre);

}  // namespace skillsynth::host::learn
