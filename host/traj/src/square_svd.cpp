#include "square_svd.hpp"

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

// Reference LAPACK's Fortran entry points (liblapack-dev); the trailing
// std::size_t are the hidden character-argument lengths of gfortran's ABI.
// The names are the library's symbols, not ours to choose.
// NOLINTBEGIN(readability-identifier-naming)
extern "C" {
void dgebrd_(const int* m, const int* n, double* a, const int* lda, double* d, double* e,
             double* tauq, double* taup, double* work, const int* lwork, int* info);
void dormbr_(const char* vect, const char* side, const char* trans, const int* m, const int* n,
             const int* k, const double* a, const int* lda, const double* tau, double* c,
             const int* ldc, double* work, const int* lwork, int* info, std::size_t vect_len,
             std::size_t side_len, std::size_t trans_len);
void dorgbr_(const char* vect, const int* m, const int* n, const int* k, double* a, const int* lda,
             const double* tau, double* work, const int* lwork, int* info, std::size_t vect_len);
void dbdsqr_(const char* uplo, const int* n, const int* ncvt, const int* nru, const int* ncc,
             double* d, double* e, double* vt, const int* ldvt, double* u, const int* ldu,
             double* c, const int* ldc, double* work, int* info, std::size_t uplo_len);
}
// NOLINTEND(readability-identifier-naming)

namespace skillsynth::host::traj {

namespace {

void check(int info, const char* routine) {
  if (info != 0) {
    throw std::runtime_error(std::string("SVD: LAPACK ") + routine + " failed (info " +
                             std::to_string(info) + ")");
  }
}

}  // namespace

SquareSvd squareSvdApplied(const Eigen::MatrixXd& m, Eigen::MatrixXd& c) {
  const int n = static_cast<int>(m.rows());
  if (m.cols() != m.rows() || c.rows() != m.rows()) {
    throw std::invalid_argument("squareSvdApplied: needs a square matrix and C with as many rows");
  }
  SquareSvd out;
  out.singular_values.resize(n);
  if (n == 0) {
    return out;
  }
  const int ncc = static_cast<int>(c.cols());
  Eigen::MatrixXd a = m;  // overwritten by the reflectors
  Eigen::VectorXd e(std::max(n - 1, 1));
  Eigen::VectorXd tauq(n);
  Eigen::VectorXd taup(n);
  // One workspace for all: (n + ncc) * 64 covers the blocked routines' needs
  // (dgebrd: (2n) * nb, dormbr: ncc * nb, dorgbr: n * nb, nb <= 64), 4n dbdsqr.
  const int lwork = (2 * n + std::max(ncc, 1)) * 64;
  std::vector<double> work(static_cast<std::size_t>(lwork));
  const int ld = n;
  const int one = 1;
  int info = 0;
  dgebrd_(&n, &n, a.data(), &ld, out.singular_values.data(), e.data(), tauq.data(), taup.data(),
          work.data(), &lwork, &info);
  check(info, "dgebrd");
  if (ncc > 0) {
    dormbr_("Q", "L", "T", &n, &ncc, &n, a.data(), &ld, tauq.data(), c.data(), &ld, work.data(),
            &lwork, &info, 1, 1, 1);
    check(info, "dormbr");
  }
  dorgbr_("P", &n, &n, &n, a.data(), &ld, taup.data(), work.data(), &lwork, &info, 1);
  check(info, "dorgbr");
  const int zero = 0;
  double unused_u = 0.0;
  double unused_c = 0.0;
  dbdsqr_("U", &n, &n, &zero, &ncc, out.singular_values.data(), e.data(), a.data(), &ld, &unused_u,
          &one, ncc > 0 ? c.data() : &unused_c, &ld, work.data(), &info, 1);
  check(info, "dbdsqr");
  out.v = a.transpose();
  return out;
}

}  // namespace skillsynth::host::traj
