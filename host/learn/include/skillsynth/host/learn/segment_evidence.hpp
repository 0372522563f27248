#pragma once
// The marginal likelihood of one segment under Bayesian linear regression
// (Fearnhead 2006; Senger et al. 2014, eq. 3): Y (l x d) = H beta + noise,
// beta ~ matrix-normal(0, D, Sigma), noise rows ~ N(0, Sigma),
// Sigma ~ inverse-Wishart(nu, Gamma). From the sufficient statistics
// A = H^T H, b = H^T Y, yy = Y^T Y, with M = (A + D^-1)^-1 and
// yPy = yy - b^T M b:
//   ln P = nu/2 ln|Gamma| - (l + nu)/2 ln|yPy + Gamma| + d/2 (ln|M| - ln|D|)
//          - l d / 2 ln pi + sum_(i=1..d) [lgamma((l + nu + 1 - i)/2) - lgamma((nu + 1 - i)/2)]
// (the reference's Particle._model_evidence). The posterior mean of the
// weights is M b. Non-RT host code.

#include <Eigen/Core>

namespace skillsynth::host::learn {

struct RegressionPrior {
  double nu = 0.0;                   ///< inverse-Wishart degrees of freedom
  Eigen::MatrixXd gamma;             ///< inverse-Wishart scale, d x d
  Eigen::MatrixXd weight_precision;  ///< D^-1, m x m (m basis functions)
  double log_det_weight_cov = 0.0;   ///< ln|D|

  /// D = diag(weight_std^2), the reference's diag(delta^2).
  static RegressionPrior make(double nu, const Eigen::MatrixXd& gamma,
                              const Eigen::VectorXd& weight_std);
};

struct SegmentStatistics {
  Eigen::MatrixXd hh;  ///< H^T H, m x m
  Eigen::MatrixXd hy;  ///< H^T Y, m x d
  Eigen::MatrixXd yy;  ///< Y^T Y, d x d
  int samples = 0;     ///< l

  static SegmentStatistics zero(Eigen::Index basis, Eigen::Index dims);
  void add(const Eigen::VectorXd& h, const Eigen::VectorXd& y);
};

struct SegmentFit {
  double log_evidence = 0.0;
  Eigen::MatrixXd weights;  ///< M b, m x d
};

/// Throws std::runtime_error where the reference raises: yPy with a negative
/// trace or |yPy + Gamma| < 0 (numerical breakdown, not bad input).
[[nodiscard]] SegmentFit fitSegment(const RegressionPrior& prior, const SegmentStatistics& stats);

}  // namespace skillsynth::host::learn
