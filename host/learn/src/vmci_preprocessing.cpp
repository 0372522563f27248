#include "skillsynth/host/learn/vmci_preprocessing.hpp"

#include <cmath>

#include "skillsynth/host/input_error.hpp"

namespace skillsynth::host::learn {

NormalizedData normalizeDifferences(const Eigen::MatrixXd& position, const Eigen::VectorXd& speed) {
  NormalizedData out;
  out.position = position.rowwise() - position.colwise().mean();
  const Eigen::Index n = position.rows();
  for (Eigen::Index c = 0; c < position.cols(); ++c) {
    const Eigen::VectorXd diff = position.col(c).tail(n - 1) - position.col(c).head(n - 1);
    const double var = (diff.array() - diff.mean()).square().mean();
    if (var > 0.0) {
      out.position.col(c) /= std::sqrt(var);
    } else {
      out.position.col(c).setZero();
    }
  }
  const double peak = speed.maxCoeff();
  if (!(peak > 0.0)) {
    throw InputError("the speed is zero throughout: nothing to segment");
  }
  out.speed = (out.position.maxCoeff() / peak) * speed;
  return out;
}

}  // namespace skillsynth::host::learn
