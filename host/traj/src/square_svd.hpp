#pragma once

#include <Eigen/Core>

namespace skillsynth::host::traj {

/// Thin SVD of a square matrix, m = U diag(s) V^T, singular values descending.
struct SquareSvd {
  Eigen::VectorXd singular_values;
  Eigen::MatrixXd u;
  Eigen::MatrixXd v;
};

/// LAPACK dgesvd (bidiagonal QR iteration) on an n x n matrix. For the
/// Gaussian fit's R (60 x 60) it is about twice as fast as Eigen's BDCSVD,
/// whose divide and conquer does not pay at this size, with the same singular
/// values up to rounding. Throws std::runtime_error if LAPACK reports no
/// convergence. Any thread (no shared state).
SquareSvd squareSvd(const Eigen::MatrixXd& m);

}  // namespace skillsynth::host::traj
