#include "skillsynth/host/traj/kicks.hpp"

#include <cmath>

namespace skillsynth::host::traj {

std::vector<Kick> detectKicks(const Eigen::MatrixXd& values_rad, double threshold_rad) {
  std::vector<Kick> kicks;
  const Eigen::Index n = values_rad.rows();
  for (Eigen::Index i = 1; i < n; ++i) {
    for (Eigen::Index j = 0; j < values_rad.cols(); ++j) {
      if (std::abs(values_rad(i, j) - values_rad(i - 1, j)) > threshold_rad) {
        Kick k;
        k.joint = j;
        k.sample = i;
        k.before_rad = values_rad(i - 1, j);
        k.at_rad = values_rad(i, j);
        if (i + 1 < n) {
          k.after_rad = values_rad(i + 1, j);
        }
        kicks.push_back(k);
      }
    }
  }
  return kicks;
}

Eigen::VectorXd maxPerCycleChange(const Eigen::MatrixXd& values_rad, bool wrap) {
  const Eigen::Index n = values_rad.rows();
  Eigen::VectorXd out = Eigen::VectorXd::Zero(values_rad.cols());
  if (n < 2) {
    return out;
  }
  out = (values_rad.bottomRows(n - 1) - values_rad.topRows(n - 1))
            .cwiseAbs()
            .colwise()
            .maxCoeff()
            .transpose();
  if (wrap) {
    out = out.cwiseMax((values_rad.row(0) - values_rad.row(n - 1)).cwiseAbs().transpose());
  }
  return out;
}

}  // namespace skillsynth::host::traj
