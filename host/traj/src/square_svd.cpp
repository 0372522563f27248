#include "square_svd.hpp"

#include <stdexcept>
#include <string>
#include <vector>

// Reference LAPACK's Fortran entry point (liblapack-dev); the trailing
// lengths are the hidden character-argument lengths of gfortran's ABI.
extern "C" void dgesvd_(const char* jobu, const char* jobvt, const int* m, const int* n, double* a,
                        const int* lda, double* s, double* u, const int* ldu, double* vt,
                        const int* ldvt, double* work, const int* lwork, int* info,
                        std::size_t jobu_len, std::size_t jobvt_len);

namespace skillsynth::host::traj {

SquareSvd squareSvd(const Eigen::MatrixXd& m) {
  const int n = static_cast<int>(m.rows());
  SquareSvd out;
  out.singular_values.resize(n);
  out.u.resize(n, n);
  Eigen::MatrixXd vt(n, n);
  Eigen::MatrixXd a = m;  // dgesvd overwrites its input
  const int ld = n > 0 ? n : 1;
  int info = 0;
  // Workspace query, then the decomposition.
  int lwork = -1;
  double query = 0.0;
  dgesvd_("S", "S", &n, &n, a.data(), &ld, out.singular_values.data(), out.u.data(), &ld, vt.data(),
          &ld, &query, &lwork, &info, 1, 1);
  lwork = static_cast<int>(query);
  std::vector<double> work(static_cast<std::size_t>(lwork > 1 ? lwork : 1));
  lwork = static_cast<int>(work.size());
  dgesvd_("S", "S", &n, &n, a.data(), &ld, out.singular_values.data(), out.u.data(), &ld, vt.data(),
          &ld, work.data(), &lwork, &info, 1, 1);
  if (info != 0) {
    throw std::runtime_error("SVD: LAPACK dgesvd failed (info " + std::to_string(info) + ")");
  }
  out.v = vt.transpose();
  return out;
}

}  // namespace skillsynth::host::traj
