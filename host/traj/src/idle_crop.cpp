#include "skillsynth/host/traj/idle_crop.hpp"

#include <algorithm>

#include "skillsynth/host/traj/tape_cycle.hpp"

namespace skillsynth::host::traj {

Eigen::Index idleCropLength(const Eigen::MatrixXd& values_rad, double threshold_rad, double rate_hz,
                            double cycle_rate_hz) {
  const Eigen::Index n = values_rad.rows();
  const CycleWindow w = CycleWindow::of(rate_hz, cycle_rate_hz);
  const double window_threshold = threshold_rad / w.scale;
  // Walk back to the last cycle whose change is above the threshold; the
  // tail after the cycle's end is idle.
  for (Eigen::Index i = n - 1; i >= 1; --i) {
    const Eigen::Index from = std::max<Eigen::Index>(0, i - w.samples);
    if ((values_rad.row(i) - values_rad.row(from)).cwiseAbs().maxCoeff() > window_threshold) {
      return i + 1;
    }
  }
  return n > 0 ? 1 : 0;
}

}  // namespace skillsynth::host::traj
