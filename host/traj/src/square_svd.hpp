#pragma once

#include <Eigen/Core>

namespace skillsynth::host::traj {

/// SVD of a square matrix m = U diag(s) V^T, singular values descending, with
/// U applied rather than formed: the caller's C (n rows) becomes U^T C.
struct SquareSvd {
  Eigen::VectorXd singular_values;
  Eigen::MatrixXd v;
};

/// LAPACK on an n x n matrix: dgebrd (bidiagonal form), dormbr (its left
/// reflectors onto C), dorgbr (right reflectors as V^T), dbdsqr (implicit
/// QR iteration, rotations onto V^T and C). What dgesvd does, minus forming
/// the n x n U, which the fit only needs as U^T C. For the Gaussian fit's R
/// (60 x 60) Eigen's BDCSVD is far slower (divide and conquer does not pay at
/// this size); the singular values agree up to rounding. Throws
/// std::runtime_error if LAPACK reports an error or no convergence. Any
/// thread (no shared state).
SquareSvd squareSvdApplied(const Eigen::MatrixXd& m, Eigen::MatrixXd& c);

}  // namespace skillsynth::host::traj
