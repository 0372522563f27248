#include "skillsynth/host/traj/idle_crop.hpp"

namespace skillsynth::host::traj {

Eigen::Index idleCropLength(const Eigen::MatrixXd& values_rad, double threshold_rad) {
  const Eigen::Index n = values_rad.rows();
  // Walk back to the last change above the threshold; everything after the
  // sample it lands on is idle.
  for (Eigen::Index i = n - 1; i >= 1; --i) {
    if ((values_rad.row(i) - values_rad.row(i - 1)).cwiseAbs().maxCoeff() > threshold_rad) {
      return i + 1;
    }
  }
  return n > 0 ? 1 : 0;
}

}  // namespace skillsynth::host::traj
