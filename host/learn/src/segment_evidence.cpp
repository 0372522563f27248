#include "skillsynth/host/learn/segment_evidence.hpp"

#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace skillsynth::host::learn {

RegressionPrior RegressionPrior::make(double nu, const Eigen::MatrixXd& gamma,
                                      const Eigen::VectorXd& weight_std) {
  RegressionPrior p;
  p.nu = nu;
  p.gamma = gamma;
  const Eigen::VectorXd variance = weight_std.array().square();
  p.weight_precision = variance.cwiseInverse().asDiagonal();
  p.log_det_weight_cov = std::log(variance.prod());
  return p;
}

SegmentStatistics SegmentStatistics::zero(Eigen::Index basis, Eigen::Index dims) {
  SegmentStatistics s;
  s.hh = Eigen::MatrixXd::Zero(basis, basis);
  s.hy = Eigen::MatrixXd::Zero(basis, dims);
  s.yy = Eigen::MatrixXd::Zero(dims, dims);
  return s;
}

void SegmentStatistics::add(const Eigen::VectorXd& h, const Eigen::VectorXd& y) {
  hh.noalias() += h * h.transpose();
  hy.noalias() += h * y.transpose();
  yy.noalias() += y * y.transpose();
  ++samples;
}

SegmentFit fitSegment(const RegressionPrior& prior, const SegmentStatistics& s) {
  const Eigen::MatrixXd m = (s.hh + prior.weight_precision).inverse();
  const Eigen::MatrixXd ypy = s.yy - s.hy.transpose() * m * s.hy;
  if (ypy.trace() < 0.0) {
    throw std::runtime_error("segment fit: yPy is not positive definite (numerical breakdown)");
  }
  const double det_posterior = (ypy + prior.gamma).determinant();
  if (det_posterior < 0.0) {
    throw std::runtime_error("segment fit: |yPy + Gamma| < 0 (Gamma too small?)");
  }
  const auto d = static_cast<double>(s.yy.rows());
  const auto l = static_cast<double>(s.samples);
  const double nu = prior.nu;
  double gamma_terms = 0.0;
  for (int i = 1; i <= static_cast<int>(d); ++i) {
    gamma_terms += std::lgamma((l + nu + 1.0 - i) / 2.0);
  }
  double gamma_prior = 0.0;
  for (int i = 1; i <= static_cast<int>(d); ++i) {
    gamma_prior += std::lgamma((nu + 1.0 - i) / 2.0);
  }
  SegmentFit fit;
  fit.log_evidence = (nu / 2.0) * std::log(prior.gamma.determinant()) -
                     ((l + nu) / 2.0) * std::log(det_posterior) +
                     (d / 2.0) * (std::log(m.determinant()) - prior.log_det_weight_cov) -
                     ((l * d) / 2.0) * std::log(std::numbers::pi) + gamma_terms - gamma_prior;
  fit.weights = m * s.hy;
  return fit;
}

}  // namespace skillsynth::host::learn
