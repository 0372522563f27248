#include "skillsynth/host/traj/kicks.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "skillsynth/host/traj/tape_cycle.hpp"

namespace skillsynth::host::traj {

double Kick::incrementAt(double offset_s) const {
  const Eigen::Index last = increment_rad.size() - 1;
  if (last < 1 || offset_s <= 0.0) {
    return 0.0;
  }
  if (offset_s >= duration_s) {
    return increment_rad[last];
  }
  const double x = offset_s / duration_s * static_cast<double>(last);
  const auto i0 = std::min<Eigen::Index>(static_cast<Eigen::Index>(std::floor(x)), last - 1);
  const double w = x - static_cast<double>(i0);
  return (1.0 - w) * increment_rad[i0] + w * increment_rad[i0 + 1];
}

namespace {

// Kicks of one joint, in time order. `col` is the joint's tape with the
// increments of the kicks found so far taken out, so a kick's slope and shape
// are measured against the smooth motion, not against an earlier kick.
void kicksOfJoint(Eigen::VectorXd col, Eigen::Index joint, const KickDetection& d,
                  const CycleWindow& w, const Eigen::VectorXd& raw, std::vector<Kick>& out) {
  const Eigen::Index n = col.size();
  const double window_threshold = d.threshold_rad / w.scale;
  const double speed_threshold = window_threshold / static_cast<double>(w.samples);
  const auto window_change = [&](Eigen::Index i) {
    return col[i] - col[std::max<Eigen::Index>(0, i - w.samples)];
  };
  Eigen::Index i = 1;
  while (i < n) {
    const double c = window_change(i);
    if (std::abs(c) <= window_threshold) {
      ++i;
      continue;
    }
    const double sign = c > 0.0 ? 1.0 : -1.0;
    Eigen::Index run_end = i;
    while (run_end + 1 < n && sign * window_change(run_end + 1) > window_threshold) {
      ++run_end;
    }
    // The rise: from the first to the last sample of the run's cycles that
    // moves faster than the threshold speed (one exists by the pigeonhole
    // principle: the cycle's change is spread over w samples).
    const Eigen::Index lo = std::max<Eigen::Index>(1, i - w.samples + 1);
    Eigen::Index first = -1;
    Eigen::Index last = -1;
    for (Eigen::Index k = lo; k <= run_end; ++k) {
      if (sign * (col[k] - col[k - 1]) > speed_threshold) {
        first = first < 0 ? k : first;
        last = k;
      }
    }
    if (first < 0) {  // rounding at the threshold: take the run itself
      first = i;
      last = run_end;
    }
    Kick k;
    k.joint = joint;
    k.start_sample = first - 1;
    k.sample = last;
    k.before_rad = raw[k.start_sample];
    k.at_rad = raw[k.sample];
    if (k.sample + 1 < n) {
      k.after_rad = raw[k.sample + 1];
    }
    k.duration_s = static_cast<double>(k.sample - k.start_sample) / d.rate_hz;
    // The slope of the two cycles before the rise (less where the tape begins).
    const Eigen::Index back = std::min<Eigen::Index>(2 * w.samples, k.start_sample);
    k.slope_rad_s = back > 0 ? (col[k.start_sample] - col[k.start_sample - back]) /
                                   static_cast<double>(back) * d.rate_hz
                             : 0.0;
    const Eigen::Index len = k.sample - k.start_sample + 1;
    k.increment_rad.resize(len);
    for (Eigen::Index s = 0; s < len; ++s) {
      k.increment_rad[s] = col[k.start_sample + s] - col[k.start_sample] -
                           k.slope_rad_s * static_cast<double>(s) / d.rate_hz;
    }
    for (Eigen::Index s = k.start_sample; s < n; ++s) {
      col[s] -= k.increment_rad[std::min(s - k.start_sample, len - 1)];
    }
    out.push_back(std::move(k));
    i = std::max(run_end, last) + 1;
  }
}

}  // namespace

std::vector<Kick> detectKicks(const Eigen::MatrixXd& values_rad, const KickDetection& detection) {
  if (!(detection.threshold_rad > 0.0) || !std::isfinite(detection.threshold_rad)) {
    throw std::invalid_argument("detectKicks: the threshold must be finite and > 0");
  }
  const CycleWindow w = CycleWindow::of(detection.rate_hz, detection.cycle_rate_hz);
  std::vector<Kick> kicks;
  for (Eigen::Index j = 0; j < values_rad.cols(); ++j) {
    kicksOfJoint(values_rad.col(j), j, detection, w, values_rad.col(j), kicks);
  }
  std::stable_sort(kicks.begin(), kicks.end(), [](const Kick& a, const Kick& b) {
    return a.sample != b.sample ? a.sample < b.sample : a.joint < b.joint;
  });
  return kicks;
}

Eigen::MatrixXd withoutKicks(const Eigen::MatrixXd& values_rad, const std::vector<Kick>& kicks) {
  Eigen::MatrixXd out = values_rad;
  const Eigen::Index n = out.rows();
  for (const Kick& k : kicks) {
    const Eigen::Index len = k.increment_rad.size();
    for (Eigen::Index s = k.start_sample; s < n && len > 0; ++s) {
      out(s, k.joint) -= k.increment_rad[std::min(s - k.start_sample, len - 1)];
    }
  }
  return out;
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
