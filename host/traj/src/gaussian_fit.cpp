#include "skillsynth/host/traj/gaussian_fit.hpp"

#include <Eigen/QR>
#include <Eigen/SVD>
#include <limits>
#include <stdexcept>
#include <utility>

#include "square_svd.hpp"

namespace skillsynth::host::traj {

GaussianBasis GaussianBasis::uniform(Eigen::Index kernels, double sigma2_s2, double duration_s) {
  if (kernels < 1 || !(sigma2_s2 > 0.0) || !(duration_s > 0.0)) {
    throw std::invalid_argument("Gaussian basis needs kernels >= 1, sigma^2 > 0 and T > 0");
  }
  GaussianBasis basis;
  basis.sigma2_s2 = sigma2_s2;
  basis.centers_s.resize(kernels);
  for (Eigen::Index k = 1; k <= kernels; ++k) {
    basis.centers_s[k - 1] = static_cast<double>(k) / static_cast<double>(kernels) * duration_s;
  }
  return basis;
}

GaussianBasis GaussianBasis::covering(Eigen::Index kernels, double sigma2_s2, double duration_s) {
  GaussianBasis basis = uniform(kernels, sigma2_s2, duration_s);
  basis.centers_s.array() -= 0.5 * duration_s / static_cast<double>(kernels);
  return basis;
}

double GaussianBasis::spacingS() const {
  return centers_s.size() > 1 ? centers_s[1] - centers_s[0] : 0.0;
}

Eigen::MatrixXd GaussianBasis::design(const Eigen::VectorXd& t_s) const {
  Eigen::MatrixXd k(t_s.size(), centers_s.size());
  const double inv_sigma2 = 1.0 / sigma2_s2;
  for (Eigen::Index c = 0; c < centers_s.size(); ++c) {
    k.col(c) = (-(t_s.array() - centers_s[c]).square() * inv_sigma2).exp().matrix();
  }
  return k;
}

double GaussianFit::conditionNumber() const {
  if (singular_values.size() == 0) {
    return std::numeric_limits<double>::infinity();
  }
  const double smallest = singular_values[singular_values.size() - 1];
  return smallest > 0.0 ? singular_values[0] / smallest : std::numeric_limits<double>::infinity();
}

Eigen::MatrixXd GaussianFit::evaluate(const Eigen::VectorXd& t_s) const {
  return basis.design(t_s) * weights;
}

GaussianFit fitGaussians(const GaussianBasis& basis, const Eigen::VectorXd& t_s,
                         const Eigen::MatrixXd& a, double rcond) {
  if (t_s.size() == 0 || t_s.size() != a.rows() || basis.size() == 0) {
    throw std::invalid_argument("fitGaussians: " + std::to_string(t_s.size()) + " times for " +
                                std::to_string(a.rows()) + " samples, " +
                                std::to_string(basis.size()) + " kernels");
  }
  const Eigen::MatrixXd k = basis.design(t_s);
  GaussianFit fit;
  fit.basis = basis;
  // Pseudo-inverse from the SVD, pinv(K) = V S^+ U^T. The kernels overlap
  // (sigma = 0.32 s against a spacing of T/N), so K can be numerically
  // rank-deficient; the SVD lets the cut-off drop the directions that would
  // only amplify noise. A tall K (the usual case, samples >> kernels) is first
  // reduced by Householder QR, K = Q R, and R (N x N) is decomposed: the
  // singular values and V are K's, U = Q U_R, and U^T A = U_R^T (Q^T A). This
  // is LAPACK's own route for tall matrices and costs a third of decomposing K.
  const Eigen::Index n_kernels = basis.size();
  Eigen::MatrixXd ut_a;
  Eigen::MatrixXd v;
  if (k.rows() >= n_kernels) {
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(k);
    const Eigen::MatrixXd r = qr.matrixQR().topRows(n_kernels).triangularView<Eigen::Upper>();
    // Q^T A in place: the reflectors applied to a copy of A, no Q formed.
    Eigen::MatrixXd qt_a = a;
    qt_a.applyOnTheLeft(qr.householderQ().adjoint());
    ut_a = qt_a.topRows(n_kernels);
    SquareSvd svd = squareSvdApplied(r, ut_a);
    fit.singular_values = std::move(svd.singular_values);
    v = std::move(svd.v);
  } else {
    const Eigen::BDCSVD<Eigen::MatrixXd> svd(k, Eigen::ComputeThinU | Eigen::ComputeThinV);
    fit.singular_values = svd.singularValues();
    ut_a = svd.matrixU().transpose() * a;
    v = svd.matrixV();
  }
  const double cutoff = rcond * (fit.singular_values.size() > 0 ? fit.singular_values[0] : 0.0);
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(fit.singular_values.size());
  for (Eigen::Index s = 0; s < fit.singular_values.size(); ++s) {
    if (fit.singular_values[s] >= cutoff && fit.singular_values[s] > 0.0) {
      inv[s] = 1.0 / fit.singular_values[s];
      ++fit.rank;
    }
  }
  fit.weights = v * (inv.asDiagonal() * ut_a);
  fit.fitted = k * fit.weights;
  return fit;
}

}  // namespace skillsynth::host::traj
