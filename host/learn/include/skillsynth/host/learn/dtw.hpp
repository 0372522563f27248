#pragma once
// Dynamic time warping between two multivariate series (rows = samples,
// columns = coordinates). The distance is the square root of the sum, along
// the optimal warping path, of the squared Euclidean distances between the
// matched samples: the convention of dtaidistance (dtw.distance) and tslearn
// (metrics.dtw). The BesMan paper's "average DTW distance" divides it by the
// larger number of samples. Non-RT host code; any thread.

#include <Eigen/Core>
#include <utility>
#include <vector>

namespace skillsynth::host::learn {

struct DtwOptions {
  /// Sakoe-Chiba band: sample i of A may match sample j of B only when
  /// -window - max(0, n_A - n_B) <= j - i <= window + max(0, n_B - n_A), so a
  /// band of 0 on series of equal length is the plain Euclidean distance.
  /// Negative: no band. (tslearn's sakoe_chiba_radius = window for equal
  /// lengths; dtaidistance's window = window + 1.)
  int window = -1;
  bool want_path = false;  ///< fill DtwResult::path
};

struct DtwResult {
  double distance = 0.0;          ///< sqrt of the summed squared distances on the path
  double average_distance = 0.0;  ///< distance / max(n_A, n_B) (BesMan's average DTW)
  /// Matched (i, j) pairs from (0, 0) to (n_A - 1, n_B - 1), when asked for.
  std::vector<std::pair<int, int>> path;
};

/// Throws std::invalid_argument for an empty series or different column counts.
[[nodiscard]] DtwResult dynamicTimeWarping(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                           const DtwOptions& options = {});

}  // namespace skillsynth::host::learn
