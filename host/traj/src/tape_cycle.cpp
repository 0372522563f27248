#include "skillsynth/host/traj/tape_cycle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace skillsynth::host::traj {

CycleWindow CycleWindow::of(double rate_hz, double cycle_rate_hz) {
  if (!(rate_hz > 0.0) || !(cycle_rate_hz > 0.0) || !std::isfinite(rate_hz) ||
      !std::isfinite(cycle_rate_hz)) {
    throw std::invalid_argument("a tape cycle needs finite rates > 0");
  }
  CycleWindow w;
  w.samples = std::max<Eigen::Index>(1, std::llround(rate_hz / cycle_rate_hz));
  w.scale = rate_hz / (static_cast<double>(w.samples) * cycle_rate_hz);
  return w;
}

Eigen::VectorXd maxChangePerCycle(const Eigen::MatrixXd& values_rad, double rate_hz,
                                  double cycle_rate_hz, bool wrap) {
  const CycleWindow w = CycleWindow::of(rate_hz, cycle_rate_hz);
  const Eigen::Index n = values_rad.rows();
  Eigen::VectorXd out = Eigen::VectorXd::Zero(values_rad.cols());
  if (n < 2) {
    return out;
  }
  // Looped, sample n follows sample n - 1 as sample 0 does.
  const Eigen::Index last = wrap ? n + std::min(w.samples, n) - 1 : n - 1;
  for (Eigen::Index i = 1; i <= last; ++i) {
    const Eigen::Index from = std::max<Eigen::Index>(0, i - w.samples);
    const auto row = [&](Eigen::Index k) { return values_rad.row(k % n); };
    out = out.cwiseMax((row(i) - row(from)).cwiseAbs().transpose());
  }
  return out * w.scale;
}

}  // namespace skillsynth::host::traj
