#include "skillsynth/host/learn/dtw.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace skillsynth::host::learn {

DtwResult dynamicTimeWarping(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                             const DtwOptions& options) {
  if (a.rows() == 0 || b.rows() == 0) {
    throw std::invalid_argument("DTW: a series has no samples");
  }
  if (a.cols() != b.cols()) {
    throw std::invalid_argument("DTW: the series have different numbers of coordinates");
  }
  const auto n = static_cast<int>(a.rows());
  const auto m = static_cast<int>(b.rows());
  const double inf = std::numeric_limits<double>::infinity();
  const bool banded = options.window >= 0;
  const int above = options.window + std::max(0, m - n);  // largest j - i
  const int below = options.window + std::max(0, n - m);  // largest i - j

  // acc(i + 1, j + 1): cheapest sum of squared distances from (0, 0) to (i, j).
  Eigen::MatrixXd acc = Eigen::MatrixXd::Constant(n + 1, m + 1, inf);
  acc(0, 0) = 0.0;
  for (int i = 0; i < n; ++i) {
    const int j_lo = banded ? std::max(0, i - below) : 0;
    const int j_hi = banded ? std::min(m - 1, i + above) : m - 1;
    for (int j = j_lo; j <= j_hi; ++j) {
      const double cost = (a.row(i) - b.row(j)).squaredNorm();
      acc(i + 1, j + 1) = cost + std::min({acc(i, j), acc(i, j + 1), acc(i + 1, j)});
    }
  }
  DtwResult r;
  r.distance = std::sqrt(acc(n, m));
  r.average_distance = r.distance / std::max(n, m);
  if (options.want_path) {
    int i = n;
    int j = m;
    while (i > 0 && j > 0) {
      r.path.emplace_back(i - 1, j - 1);
      const double diag = acc(i - 1, j - 1);
      const double up = acc(i - 1, j);
      const double left = acc(i, j - 1);
      if (diag <= up && diag <= left) {
        --i;
        --j;
      } else if (up <= left) {
        --i;
      } else {
        --j;
      }
    }
    std::reverse(r.path.begin(), r.path.end());
  }
  return r;
}

}  // namespace skillsynth::host::learn
