#include "skillsynth/host/traj/prepare.hpp"

#include <cmath>
#include <sstream>

#include "skillsynth/host/traj/idle_crop.hpp"

namespace skillsynth::host::traj {

namespace {

void checkOptions(const PrepareOptions& o) {
  const auto bad = [](const std::string& what) { throw PrepareError(what); };
  if (!(o.idle_threshold_rad >= 0.0) || !std::isfinite(o.idle_threshold_rad)) {
    bad("--idle-threshold-deg must be a finite value >= 0");
  }
  if (!(o.kick_threshold_rad > 0.0) || !std::isfinite(o.kick_threshold_rad)) {
    bad("--kick-threshold-deg must be a finite value > 0");
  }
  if (o.kernels < 1) {
    bad("--kernels must be at least 1");
  }
  if (!(o.sigma2_s2 > 0.0) || !std::isfinite(o.sigma2_s2)) {
    bad("--sigma2 must be a finite value > 0 (seconds squared)");
  }
  if (!(o.speedup > 0.0) || !std::isfinite(o.speedup)) {
    bad("--speedup must be a finite value > 0");
  }
  if (!(o.output_rate_hz >= 0.0) || !std::isfinite(o.output_rate_hz)) {
    bad("--rate must be a finite value > 0 (Hz)");
  }
  if (!(o.loop_blend_s >= 0.0) || !std::isfinite(o.loop_blend_s)) {
    bad("--loop-blend must be a finite value >= 0 (seconds)");
  }
}

// The raw tape at arbitrary times (--no-smooth): linear interpolation between
// samples of a uniform-rate recording.
Eigen::MatrixXd interpolateRaw(const Eigen::MatrixXd& a, double rate_hz,
                               const Eigen::VectorXd& times_s) {
  Eigen::MatrixXd out(times_s.size(), a.cols());
  const Eigen::Index last = a.rows() - 1;
  for (Eigen::Index m = 0; m < times_s.size(); ++m) {
    const double x = times_s[m] * rate_hz;
    auto i0 = static_cast<Eigen::Index>(std::floor(x));
    i0 = std::clamp<Eigen::Index>(i0, 0, std::max<Eigen::Index>(last - 1, 0));
    const double w = std::clamp(x - static_cast<double>(i0), 0.0, 1.0);
    out.row(m) = last == 0 ? a.row(0) : ((1.0 - w) * a.row(i0) + w * a.row(i0 + 1)).eval();
  }
  return out;
}

}  // namespace

PreparedTrajectory prepareTrajectory(const Eigen::VectorXd& t_s, const Eigen::MatrixXd& values_rad,
                                     const PrepareOptions& options) {
  checkOptions(options);
  if (t_s.size() != values_rad.rows()) {
    throw PrepareError("prepareTrajectory: " + std::to_string(t_s.size()) + " times for " +
                       std::to_string(values_rad.rows()) + " samples");
  }
  if (t_s.size() < 2) {
    throw PrepareError(
        "too short: " + std::to_string(t_s.size()) + " sample(s); a trajectory needs at least two",
        t_s.size() - 1);
  }
  PreparedTrajectory out;
  const Eigen::Index n_in = t_s.size();
  out.input_rate_hz = static_cast<double>(n_in - 1) / (t_s[n_in - 1] - t_s[0]);
  out.output_rate_hz = options.output_rate_hz > 0.0 ? options.output_rate_hz : out.input_rate_hz;
  const double rate = out.output_rate_hz;
  const double alpha = options.speedup;

  // 1. Crop.
  out.kept_samples = idleCropLength(values_rad, options.idle_threshold_rad);
  if (out.kept_samples < 2) {
    throw PrepareError(
        "too short: nothing but idle samples (no joint changes by more than the "
        "idle threshold between two samples)",
        0);
  }
  const Eigen::Index n = out.kept_samples;
  const Eigen::VectorXd tt = t_s.head(n).array() - t_s[0];
  const Eigen::MatrixXd a = values_rad.topRows(n);
  out.duration_s = tt[n - 1];
  out.max_change_before_rad = maxPerCycleChange(a);

  // 2. Kicks, on the raw (cropped) tape.
  const std::vector<Kick> kicks = detectKicks(a, options.kick_threshold_rad);

  // 4. Output times s_m = m / rate, s_m <= T / alpha; the slack keeps the end
  // sample when T / alpha is a whole number of periods up to rounding.
  const auto count =
      static_cast<Eigen::Index>(std::floor(out.duration_s / alpha * rate + 1e-9)) + 1;
  out.t_s = Eigen::VectorXd::LinSpaced(count, 0.0, static_cast<double>(count - 1)) / rate;
  const Eigen::VectorXd warped = alpha * out.t_s;

  // 3. Smoothing, evaluated at the warped times.
  if (options.smooth) {
    const GaussianBasis basis =
        GaussianBasis::uniform(options.kernels, options.sigma2_s2, out.duration_s);
    out.fit = fitGaussians(basis, tt, a);
    out.values_rad = out.fit->evaluate(warped);
    out.rms_residual_rad =
        ((out.fit->fitted - a).array().square().colwise().mean().sqrt()).matrix().transpose();
  } else {
    out.values_rad = interpolateRaw(a, out.input_rate_hz, warped);
    out.rms_residual_rad = Eigen::VectorXd::Zero(a.cols());
  }

  // 5. Superimpose the kicks, in order of i (detectKicks' order), a later one
  // overwriting an earlier one where they overlap.
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> is_kick =
      Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>::Constant(count, a.cols(), false);
  out.kicks.reserve(kicks.size());
  for (const Kick& k : kicks) {
    const auto m = static_cast<Eigen::Index>(std::floor(tt[k.sample] * rate / alpha + 0.5));
    out.kicks.push_back({k, m});
    if (!options.kicks) {
      continue;
    }
    const auto put = [&](Eigen::Index row, double v) {
      if (row >= 0 && row < count) {
        out.values_rad(row, k.joint) = v;
        is_kick(row, k.joint) = true;
      }
    };
    put(m - 1, k.before_rad);
    put(m, k.at_rad);
    if (k.after_rad) {
      put(m + 1, *k.after_rad);
    }
  }

  // 6. Loop: the last blend_samples samples run linearly from the window's
  // first sample towards sample 0, which the player reaches one period after
  // the last sample; kick samples keep their values.
  if (options.loop) {
    const auto blend_samples = static_cast<Eigen::Index>(std::llround(options.loop_blend_s * rate));
    if (blend_samples > count - 2) {
      std::ostringstream msg;
      msg << "the loop blend (" << options.loop_blend_s << " s) is not shorter than the output ("
          << out.outputDurationS() << " s)";
      throw PrepareError(msg.str(), n - 1);
    }
    const Eigen::Index w = count - 1 - blend_samples;
    out.loop_window_start = w;
    const auto span = static_cast<double>(count - w);
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      const double from = out.values_rad(w, j);
      const double to = out.values_rad(0, j);
      for (Eigen::Index m = w + 1; m < count; ++m) {
        if (!is_kick(m, j)) {
          out.values_rad(m, j) = from + (to - from) * static_cast<double>(m - w) / span;
        }
      }
    }
  }
  out.max_change_after_rad = maxPerCycleChange(out.values_rad, options.loop);
  return out;
}

}  // namespace skillsynth::host::traj
