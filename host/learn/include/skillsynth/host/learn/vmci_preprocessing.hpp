#pragma once
// vMCI's preprocessing (the reference's preprocessing.normalize_differences):
// positions to zero mean and unit (population) variance of their first
// differences per column; the speed scaled so that its maximum equals the
// largest normalised position value. Non-RT host code.

#include <Eigen/Core>

namespace skillsynth::host::learn {

struct NormalizedData {
  Eigen::MatrixXd position;  ///< samples x d
  Eigen::VectorXd speed;     ///< samples
};

/// A constant column becomes 0 (the reference would divide 0 by 0). Throws
/// InputError when the speed is zero throughout (nothing moves).
[[nodiscard]] NormalizedData normalizeDifferences(const Eigen::MatrixXd& position,
                                                  const Eigen::VectorXd& speed);

}  // namespace skillsynth::host::learn
