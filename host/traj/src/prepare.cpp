#include "skillsynth/host/traj/prepare.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "skillsynth/host/traj/idle_crop.hpp"

namespace skillsynth::host::traj {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

void checkOptions(const PrepareOptions& o) {
  const auto bad = [](const std::string& what) { throw PrepareError(what); };
  const auto within = [](double v, double lo, double hi) {
    return std::isfinite(v) && v >= lo && v <= hi;
  };
  if (!(o.idle_threshold_rad >= 0.0) || !std::isfinite(o.idle_threshold_rad)) {
    bad("--idle-threshold-deg must be a finite value >= 0");
  }
  if (!(o.kick_threshold_rad > 0.0) || !std::isfinite(o.kick_threshold_rad)) {
    bad("--kick-threshold-deg must be a finite value > 0");
  }
  if (!(o.cycle_rate_hz > 0.0) || !within(o.cycle_rate_hz, 0.0, kMaxRateHz)) {
    bad("--cycle-rate must be in (0, " + num(kMaxRateHz) + "] Hz");
  }
  if (o.kernels < 0 || o.kernels > kMaxKernels) {
    bad("--kernels must be in [1, " + std::to_string(kMaxKernels) + "]");
  }
  if (o.kernels == 0 &&
      (!(o.kernels_per_s > 0.0) || !within(o.kernels_per_s, 0.0, kMaxKernelsPerS))) {
    bad("--kernels-per-s must be in (0, " + num(kMaxKernelsPerS) + "]");
  }
  if (!(o.sigma2_s2 > 0.0) || !within(o.sigma2_s2, 0.0, kMaxSigma2S2)) {
    bad("--sigma2 must be in (0, " + num(kMaxSigma2S2) + "] s^2");
  }
  if (!within(o.speedup, kMinSpeedup, kMaxSpeedup)) {
    bad("--speedup must be in [" + num(kMinSpeedup) + ", " + num(kMaxSpeedup) + "]");
  }
  if (!within(o.output_rate_hz, 0.0, kMaxRateHz)) {
    bad("--rate must be in (0, " + num(kMaxRateHz) + "] Hz");
  }
  if (!within(o.loop_blend_s, 0.0, 1e6)) {
    bad("--loop-blend must be a finite value >= 0 (seconds)");
  }
  if ((o.from_s && !std::isfinite(*o.from_s)) || (o.to_s && !std::isfinite(*o.to_s)) ||
      (o.from_s && o.to_s && !(*o.from_s < *o.to_s))) {
    bad("--from and --to must be finite with --from < --to (seconds of the recording)");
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

// N from the options: fixed, or the density times T (at least one kernel).
Eigen::Index kernelCount(const PrepareOptions& o, double duration_s) {
  if (o.kernels > 0) {
    return o.kernels;
  }
  const double n = std::round(o.kernels_per_s * duration_s);
  // The clamp only keeps the conversion defined; refuseLargeFit says no.
  return static_cast<Eigen::Index>(std::clamp(n, 1.0, 1e12));
}

// What would not fit in memory is refused with its numbers, before the basis
// is even allocated.
void refuseLargeFit(Eigen::Index n, Eigen::Index samples, double duration_s) {
  if (n > kMaxKernels ||
      static_cast<double>(n) * static_cast<double>(samples) > kMaxDesignEntries) {
    throw PrepareError("the fit would need " + std::to_string(n) + " kernels (T = " +
                       num(duration_s) + " s at " + num(static_cast<double>(n) / duration_s) +
                       " per s) for " + std::to_string(samples) + " samples, above the " +
                       std::to_string(kMaxKernels) + " kernels or " + num(kMaxDesignEntries) +
                       " matrix entries prepare allows; cut the take with --from/--to or lower "
                       "--kernels-per-s");
  }
}

// The kernels must cover [0, T] densely enough for the fit to be the
// smoothing the study validated: warnings where they do not.
void checkBasis(const GaussianBasis& basis, Eigen::Index samples, double duration_s,
                const PrepareOptions& o, std::vector<std::string>& warnings) {
  const Eigen::Index n = basis.size();
  const double sigma_s = std::sqrt(o.sigma2_s2);
  const double h = n > 1 ? basis.spacingS() : duration_s;
  if (h > sigma_s) {
    warnings.push_back("kernel spacing " + num(h) + " s is wider than sigma = " + num(sigma_s) +
                       " s (N = " + std::to_string(n) + " over T = " + num(duration_s) +
                       " s): the fit sags between kernels; raise --kernels-per-s to at least " +
                       num(1.0 / sigma_s) + " (the study: " + num(kStudyKernelsPerS) + ")");
  }
  if (n > samples) {
    warnings.push_back(std::to_string(n) + " kernels for " + std::to_string(samples) +
                       " samples: the fit interpolates the noise; lower --kernels-per-s");
  }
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
  const Eigen::Index n_all = t_s.size();
  out.input_rate_hz = static_cast<double>(n_all - 1) / (t_s[n_all - 1] - t_s[0]);
  out.output_rate_hz = options.output_rate_hz > 0.0 ? options.output_rate_hz : out.input_rate_hz;
  const double rate = out.output_rate_hz;
  const double alpha = options.speedup;

  // 0. Cut.
  Eigen::Index first = 0;
  Eigen::Index end = n_all;
  if (options.from_s) {
    while (first < n_all && t_s[first] < *options.from_s - 1e-9) {
      ++first;
    }
  }
  if (options.to_s) {
    while (end > first && t_s[end - 1] > *options.to_s + 1e-9) {
      --end;
    }
  }
  if (end - first < 2) {
    throw PrepareError("--from/--to keep " +
                           std::to_string(std::max<Eigen::Index>(end - first, 0)) +
                           " sample(s) of the recording's " + num(t_s[0]) + " .. " +
                           num(t_s[n_all - 1]) + " s; prepare needs at least two",
                       std::min(first, n_all - 1));
  }
  out.first_sample = first;
  const Eigen::MatrixXd cut = values_rad.middleRows(first, end - first);

  // 1. Crop.
  out.kept_samples =
      idleCropLength(cut, options.idle_threshold_rad, out.input_rate_hz, options.cycle_rate_hz);
  if (out.kept_samples < 2) {
    throw PrepareError(
        "too short: nothing but idle samples (no joint changes by more than the "
        "idle threshold per cycle)",
        first);
  }
  const Eigen::Index n = out.kept_samples;
  const Eigen::VectorXd tt = t_s.segment(first, n).array() - t_s[first];
  const Eigen::MatrixXd a = cut.topRows(n);
  out.duration_s = tt[n - 1];
  out.max_change_before_rad = maxChangePerCycle(a, out.input_rate_hz, options.cycle_rate_hz);

  // 2. Kicks, on the raw (cut and cropped) tape.
  const std::vector<Kick> kicks = detectKicks(
      a, KickDetection{options.kick_threshold_rad, out.input_rate_hz, options.cycle_rate_hz});

  // 4. Output times s_m = m / rate, s_m <= T / alpha; the slack keeps the end
  // sample when T / alpha is a whole number of periods up to rounding.
  const double count_d = std::floor(out.duration_s / alpha * rate + 1e-9) + 1.0;
  if (count_d > static_cast<double>(kMaxOutputSamples)) {
    throw PrepareError("the output would have " + num(count_d) + " samples (T = " +
                       num(out.duration_s) + " s, alpha = " + num(alpha) + ", " + num(rate) +
                       " Hz), above the " + std::to_string(kMaxOutputSamples) + " prepare allows");
  }
  const auto count = static_cast<Eigen::Index>(count_d);
  out.t_s = Eigen::VectorXd::LinSpaced(count, 0.0, static_cast<double>(count - 1)) / rate;
  const Eigen::VectorXd warped = alpha * out.t_s;

  // 3. Smoothing of the tape without the kicks' increments, so the fit has no
  // jump to smear into the samples around a kick (with --no-kicks: of the
  // tape as it is, the study's smoothing alone), evaluated at the warped times.
  const Eigen::MatrixXd smooth_part = options.kicks ? withoutKicks(a, kicks) : a;
  if (options.smooth) {
    const Eigen::Index n_kernels = kernelCount(options, out.duration_s);
    refuseLargeFit(n_kernels, n, out.duration_s);
    const GaussianBasis basis =
        GaussianBasis::covering(n_kernels, options.sigma2_s2, out.duration_s);
    checkBasis(basis, n, out.duration_s, options, out.warnings);
    out.fit = fitGaussians(basis, tt, smooth_part);
    out.values_rad = out.fit->evaluate(warped);
    const Eigen::MatrixXd residual = out.fit->fitted - smooth_part;
    out.rms_residual_rad = residual.array().square().colwise().mean().sqrt().matrix().transpose();
    out.max_residual_rad = residual.cwiseAbs().colwise().maxCoeff().transpose();
    // Valid range: the smoothing should miss the tape by well under a kick,
    // and must not itself make changes a kick would.
    Eigen::Index worst_joint = 0;
    Eigen::Index worst_sample = 0;
    const double worst = residual.cwiseAbs().maxCoeff(&worst_sample, &worst_joint);
    if (worst > 0.5 * options.kick_threshold_rad) {
      out.warnings.push_back("the fit misses the tape by up to " + num(worst / kRadPerDeg) +
                             " deg (joint " + std::to_string(worst_joint) +
                             " at t = " + num(tt[worst_sample]) +
                             " s), more than half the kick threshold: "
                             "raise --kernels-per-s or lower --sigma2");
    }
    const Eigen::VectorXd smooth_steps =
        maxChangePerCycle(out.fit->fitted, out.input_rate_hz, options.cycle_rate_hz);
    Eigen::Index step_joint = 0;
    const double step = smooth_steps.maxCoeff(&step_joint);
    if (step > options.kick_threshold_rad) {
      out.warnings.push_back("the smoothing itself changes joint " + std::to_string(step_joint) +
                             " by " + num(step / kRadPerDeg) +
                             " deg per cycle, above the kick threshold");
    }
  } else {
    out.values_rad = interpolateRaw(smooth_part, out.input_rate_hz, warped);
    out.rms_residual_rad = Eigen::VectorXd::Zero(a.cols());
    out.max_residual_rad = Eigen::VectorXd::Zero(a.cols());
  }

  // 5. The kicks, in time: the rise starts at the output sample nearest
  // t_start / alpha and lasts what it lasted on the tape.
  out.kicks.reserve(kicks.size());
  for (const Kick& k : kicks) {
    PlacedKick pk;
    pk.kick = k;
    pk.start_s = std::round(tt[k.start_sample] / alpha * rate) / rate;
    pk.output_sample =
        static_cast<Eigen::Index>(std::ceil((pk.start_s + k.duration_s) * rate - 1e-6));
    pk.kick.start_sample += first;
    pk.kick.sample += first;
    out.kicks.push_back(pk);
  }
  const auto increment = [&](const PlacedKick& pk, Eigen::Index m) {
    return pk.kick.incrementAt(out.t_s[m] - pk.start_s);
  };

  // 6. Loop: the smooth part (with the kicks finished before the window) of
  // the last blend_samples samples runs linearly from the window's first
  // sample towards sample 0, which the player reaches one period after the
  // last sample, less the amplitudes of the kicks still to come in the window:
  // they ride on the blend, so the wrap lands on sample 0 with them.
  Eigen::Index w = count;
  if (options.loop) {
    const auto blend_samples = static_cast<Eigen::Index>(std::llround(options.loop_blend_s * rate));
    if (blend_samples > count - 2) {
      std::ostringstream msg;
      msg << "the loop blend (" << options.loop_blend_s << " s) is not shorter than the output ("
          << out.outputDurationS() << " s)";
      throw PrepareError(msg.str(), first + n - 1);
    }
    w = count - 1 - blend_samples;
    out.loop_window_start = w;
  }
  const double s_w = out.t_s[std::min(w, count - 1)];
  const auto in_window = [&](const PlacedKick& pk) {
    return options.loop && pk.start_s + pk.kick.duration_s > s_w + 1e-12;
  };
  if (options.kicks) {
    for (const PlacedKick& pk : out.kicks) {
      if (!in_window(pk)) {
        for (Eigen::Index m = 0; m < count; ++m) {
          out.values_rad(m, pk.kick.joint) += increment(pk, m);
        }
      }
    }
  }
  if (options.loop) {
    const auto span = static_cast<double>(count - w);
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      double to = out.values_rad(0, j);
      for (const PlacedKick& pk : out.kicks) {
        if (options.kicks && in_window(pk) && pk.kick.joint == j) {
          to -= pk.kick.amplitudeRad();
        }
      }
      const double from = out.values_rad(w, j);
      for (Eigen::Index m = w + 1; m < count; ++m) {
        out.values_rad(m, j) = from + (to - from) * static_cast<double>(m - w) / span;
      }
    }
  }
  if (options.kicks) {
    for (const PlacedKick& pk : out.kicks) {
      if (in_window(pk)) {
        for (Eigen::Index m = 0; m < count; ++m) {
          out.values_rad(m, pk.kick.joint) += increment(pk, m);
        }
      }
    }
  }
  out.max_change_after_rad =
      maxChangePerCycle(out.values_rad, rate, options.cycle_rate_hz, options.loop);
  return out;
}

}  // namespace skillsynth::host::traj
