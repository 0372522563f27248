#pragma once
// Step 3 of `prepare` (issue 5, after Oztop et al.): each joint's tape becomes
// a weighted sum of N Gaussian kernels, theta~(t) = k(t) W with W = pinv(K) A.
// The analytic form is what lets the trajectory be evaluated at alpha * t.
//
// Non-RT only.

#include <Eigen/Core>

namespace skillsynth::host::traj {

/// N Gaussian kernels phi_k(t) = exp(-(t - c_k)^2 / sigma^2).
struct GaussianBasis {
  Eigen::VectorXd centers_s;  ///< c_k, seconds
  double sigma2_s2 = 0.1;     ///< sigma^2, seconds squared (the study's value)

  /// The study's basis: c_k = (k / N) T for k = 1..N. Throws
  /// std::invalid_argument unless kernels >= 1, sigma2_s2 > 0, duration_s > 0.
  /// It leaves t = 0 without a kernel of its own, which long recordings show
  /// (issue 9): prepare uses covering().
  [[nodiscard]] static GaussianBasis uniform(Eigen::Index kernels, double sigma2_s2,
                                             double duration_s);

  /// N kernels spaced T / N apart as in the study, centred in their share of
  /// [0, T]: c_k = (k - 1/2) T / N for k = 1..N, so both ends are covered
  /// alike. Same preconditions as uniform().
  [[nodiscard]] static GaussianBasis covering(Eigen::Index kernels, double sigma2_s2,
                                              double duration_s);

  /// Distance between neighbouring centres, seconds (0 for one kernel).
  [[nodiscard]] double spacingS() const;

  [[nodiscard]] Eigen::Index size() const { return centers_s.size(); }

  /// Design matrix: one row per time, K(i, k) = phi_k(t_i).
  [[nodiscard]] Eigen::MatrixXd design(const Eigen::VectorXd& t_s) const;
};

/// Least-squares weights of a basis for samples A (samples x joints).
struct GaussianFit {
  GaussianBasis basis;
  Eigen::MatrixXd weights;          ///< W, kernels x joints, in A's unit
  Eigen::VectorXd singular_values;  ///< of K, descending
  Eigen::Index rank = 0;            ///< singular values kept in pinv(K)
  Eigen::MatrixXd fitted;           ///< K W: theta~ at the fitted sample times

  /// sigma_max / sigma_min of K (infinity if sigma_min is 0): how close the
  /// overlapping kernels are to linear dependence.
  [[nodiscard]] double conditionNumber() const;

  /// theta~(t) for each time: rows = times, columns = joints.
  [[nodiscard]] Eigen::MatrixXd evaluate(const Eigen::VectorXd& t_s) const;
};

/// Relative cut-off of the pseudo-inverse (issue 5): singular values below
/// kPinvRcond times the largest count as zero.
inline constexpr double kPinvRcond = 1e-10;

/// W = pinv(K) A, with K = basis.design(t_s), computed by SVD with singular
/// values below `rcond` times the largest treated as zero. Throws
/// std::invalid_argument if t_s and A have different row counts or are empty.
[[nodiscard]] GaussianFit fitGaussians(const GaussianBasis& basis, const Eigen::VectorXd& t_s,
                                       const Eigen::MatrixXd& a, double rcond = kPinvRcond);

}  // namespace skillsynth::host::traj
