#pragma once
// Tapes for the prepare tests (issue 9): a smooth two-sine motion of known
// form, with or without planted kicks, at any rate and length, and the
// synthetic swap resampled to another rate.

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <vector>

#include "skillsynth/host/traj/prepare.hpp"
#include "skillsynth/host/traj/synth_demo.hpp"
#include "skillsynth/host/traj/uniform_rate.hpp"

namespace skillsynth::host::traj::test {

/// Joint j of the smooth motion at time t, rad: two sines of 20 and 6 deg
/// (0.2 Hz and 0.53 Hz), so about 0.85 deg per 30 Hz sample at most.
inline double smoothMotion(Eigen::Index j, double t) {
  const double jd = static_cast<double>(j);
  return kRadPerDeg * (30.0 + 20.0 * std::sin(2.0 * std::numbers::pi * 0.2 * t + jd) +
                       6.0 * std::sin(2.0 * std::numbers::pi * 0.53 * t + 2.0 * jd));
}

/// A planted kick: on `joint`, rising linearly by `amplitude_rad` over
/// `rise_s` from `t_s` on, then decaying back with time constant `decay_s`.
struct PlantedKick {
  Eigen::Index joint = 0;
  double t_s = 0.0;
  double amplitude_rad = 8.0 * kRadPerDeg;
  double rise_s = 1.0 / 30.0;
  double decay_s = 0.5;

  [[nodiscard]] double at(double t) const {
    if (t <= t_s) {
      return 0.0;
    }
    const double rise = std::min(1.0, (t - t_s) / rise_s);
    return amplitude_rad * rise * std::exp(-std::max(0.0, t - t_s - rise_s) / decay_s);
  }
};

struct Tape {
  Eigen::VectorXd t_s;
  Eigen::MatrixXd values_rad;
};

/// `joints` joints of smoothMotion for `duration_s` at `rate_hz`, plus `kicks`.
inline Tape twoSineTape(double duration_s, double rate_hz, Eigen::Index joints,
                        const std::vector<PlantedKick>& kicks = {}) {
  Tape tape;
  const auto n = static_cast<Eigen::Index>(std::llround(duration_s * rate_hz)) + 1;
  tape.t_s = Eigen::VectorXd::LinSpaced(n, 0.0, static_cast<double>(n - 1)) / rate_hz;
  tape.values_rad.resize(n, joints);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < joints; ++j) {
      double v = smoothMotion(j, tape.t_s[i]);
      for (const PlantedKick& k : kicks) {
        v += k.joint == j ? k.at(tape.t_s[i]) : 0.0;
      }
      tape.values_rad(i, j) = v;
    }
  }
  return tape;
}

/// The synthetic swap (seed 1) in rad, at 30 Hz or linearly resampled to
/// `rate_hz` (what a controller's interpolated reference of it looks like).
inline Tape swapTape(double rate_hz = kSynthRateHz) {
  const SyntheticSwap swap = synthesizeBallSwap(1);
  Tape tape;
  std::vector<double> t = swap.recording.t_s;
  Eigen::MatrixXd v = valuesRad(swap.recording);
  if (rate_hz != kSynthRateHz) {
    std::vector<double> t_out;
    v = resampleUniform(t, v, 1.0 / rate_hz, t_out);
    t = t_out;
  }
  tape.t_s = Eigen::Map<const Eigen::VectorXd>(t.data(), static_cast<Eigen::Index>(t.size()));
  tape.values_rad = v;
  return tape;
}

}  // namespace skillsynth::host::traj::test
