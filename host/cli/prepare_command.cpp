// `skillsynth prepare IN.csv -o OUT.csv`: the recorded operator performance
// becomes a smooth, faster, optionally looped trajectory that keeps the kicks
// (issues 5 and 9; the pipeline is in host/traj/prepare.hpp). With --robot the
// result is checked against the robot's joint limits before anything is
// written; the outputs (CSV, kicks, plot) appear all or none.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/recording.hpp"
#include "skillsynth/host/traj/prepare_recording.hpp"
#include "skillsynth/host/traj/robot_limits.hpp"
#include "skillsynth/host/traj/trajectory_plot.hpp"

namespace skillsynth::cli {
namespace {

struct PrepareCliOptions {
  std::string input;
  std::string output;
  double idle_threshold_deg = 0.2;
  double kick_threshold_deg = 4.5;
  double cycle_rate_hz = host::traj::kStudyCycleRateHz;
  double kernels_per_s = host::traj::kStudyKernelsPerS;
  int kernels = 0;  // 0: from the density
  double sigma2_s2 = 0.1;
  std::optional<double> from_s;
  std::optional<double> to_s;
  std::string robot;
  double accel_max_rad_s2 = 0.0;
  double speedup = 1.0;
  double rate_hz = 0.0;  // 0: the input rate
  bool loop = false;
  double loop_blend_s = 0.3;
  bool no_kicks = false;
  bool no_smooth = false;
  bool resample = false;
  std::string kicks_out;
  std::string plot;
  bool json = false;
};

std::string fmt(double v, const char* spec = "%.4g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, spec, v);
  return buf;
}

// JSON has no infinity; a singular K reports null.
nlohmann::json finiteOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nullptr;
}

void printText(const PrepareCliOptions& o, const host::traj::PreparedRecording& p) {
  const auto& tr = p.trajectory;
  const auto& cols = p.input.columns;
  std::vector<int> kicks_per_joint(cols.size(), 0);
  for (const auto& k : tr.kicks) {
    ++kicks_per_joint[static_cast<std::size_t>(k.kick.joint)];
  }
  std::ostream& os = std::cout;
  os << "prepare: " << o.input << " -> " << o.output << "\n"
     << "  input      " << p.input.sampleCount() << " samples at " << fmt(tr.input_rate_hz) << " Hz"
     << (p.resampled ? " (resampled)" : "") << "; idle crop keeps " << tr.kept_samples
     << ", T = " << fmt(tr.duration_s) << " s\n"
     << "  output     " << tr.t_s.size() << " samples at " << fmt(tr.output_rate_hz)
     << " Hz, duration " << fmt(tr.outputDurationS())
     << " s (T/alpha = " << fmt(tr.duration_s / o.speedup) << " s)" << (o.loop ? ", looped" : "")
     << "\n"
     << "  speed-up   alpha = " << fmt(o.speedup) << "\n";
  if (tr.fit) {
    os << "  smoothing  N = " << tr.fit->basis.size()
       << " Gaussians, sigma^2 = " << fmt(o.sigma2_s2)
       << " s^2, cond(K) = " << fmt(tr.fit->conditionNumber(), "%.3e") << ", rank " << tr.fit->rank
       << " of " << tr.fit->basis.size() << " (singular values below 1e-10 x max cut)\n";
  } else {
    os << "  smoothing  off (--no-smooth: the raw tape)\n";
  }
  os << "  kicks      " << tr.kicks.size()
     << (o.no_kicks ? " found, not superimposed" : " superimposed") << " (threshold "
     << fmt(o.kick_threshold_deg) << " deg per " << fmt(o.cycle_rate_hz) << " Hz cycle)\n";
  for (const auto& k : tr.kicks) {
    const auto unit = host::columnUnit(cols[static_cast<std::size_t>(k.kick.joint)]);
    os << "    " << cols[static_cast<std::size_t>(k.kick.joint)]
       << " at t = " << fmt(p.input.t_s[static_cast<std::size_t>(k.kick.sample)])
       << " s: amplitude " << fmt(host::fromRad(k.kick.amplitudeRad(), unit)) << " over "
       << fmt(k.kick.duration_s * 1e3) << " ms, output t = " << fmt(k.start_s) << " s\n";
  }
  os << "  per joint, in the column's unit (changes per cycle):\n"
     << "    joint                 kicks  rms residual  max change before  max change after\n";
  double before_all_deg = 0.0;
  double after_all_deg = 0.0;
  for (std::size_t j = 0; j < cols.size(); ++j) {
    const auto unit = host::columnUnit(cols[j]);
    const auto e = static_cast<Eigen::Index>(j);
    char line[160];
    std::snprintf(line, sizeof line, "    %-22s %5d  %12.4g  %17.4g  %16.4g\n", cols[j].c_str(),
                  kicks_per_joint[j], host::fromRad(tr.rms_residual_rad[e], unit),
                  host::fromRad(tr.max_change_before_rad[e], unit),
                  host::fromRad(tr.max_change_after_rad[e], unit));
    os << line;
    before_all_deg = std::max(before_all_deg, tr.max_change_before_rad[e] / host::traj::kRadPerDeg);
    after_all_deg = std::max(after_all_deg, tr.max_change_after_rad[e] / host::traj::kRadPerDeg);
  }
  os << "  largest per-cycle change: before " << fmt(before_all_deg) << " deg, after "
     << fmt(after_all_deg) << " deg" << (o.loop ? " (including the loop wrap)" : "") << "\n";
}

nlohmann::json summaryJson(const PrepareCliOptions& o, const host::traj::PreparedRecording& p) {
  const auto& tr = p.trajectory;
  nlohmann::json j;
  j["input"] = o.input;
  j["output"] = o.output;
  j["input_samples"] = p.input.sampleCount();
  j["resampled"] = p.resampled;
  j["input_rate_hz"] = tr.input_rate_hz;
  j["kept_samples"] = tr.kept_samples;
  j["duration_s"] = tr.duration_s;
  j["output_samples"] = tr.t_s.size();
  j["output_rate_hz"] = tr.output_rate_hz;
  j["output_duration_s"] = tr.outputDurationS();
  j["speedup"] = o.speedup;
  j["smooth"] = tr.fit.has_value();
  j["sigma2_s2"] = o.sigma2_s2;
  j["cycle_rate_hz"] = o.cycle_rate_hz;
  j["first_input_sample"] = tr.first_sample;
  if (tr.fit) {
    j["kernels"] = tr.fit->basis.size();
    j["kernel_spacing_s"] = tr.fit->basis.spacingS();
    j["condition_number"] = finiteOrNull(tr.fit->conditionNumber());
    j["rank"] = tr.fit->rank;
  }
  j["warnings"] = tr.warnings;
  j["loop"] = o.loop;
  if (o.loop) {
    j["loop_blend_s"] = o.loop_blend_s;
    j["loop_window_start_sample"] = tr.loop_window_start;
  }
  j["kicks_superimposed"] = !o.no_kicks;
  j["kick_threshold_rad"] = o.kick_threshold_deg * host::traj::kRadPerDeg;
  nlohmann::json kicks = nlohmann::json::array();
  for (const auto& k : tr.kicks) {
    kicks.push_back({{"joint", p.input.columns[static_cast<std::size_t>(k.kick.joint)]},
                     {"input_start_sample", k.kick.start_sample},
                     {"input_sample", k.kick.sample},
                     {"input_t_s", p.input.t_s[static_cast<std::size_t>(k.kick.sample)]},
                     {"duration_s", k.kick.duration_s},
                     {"output_t_s", k.start_s},
                     {"output_sample", k.output_sample},
                     {"amplitude_rad", k.kick.amplitudeRad()},
                     {"change_rad", k.kick.changeRad()}});
  }
  j["kicks"] = kicks;
  nlohmann::json joints = nlohmann::json::array();
  for (std::size_t c = 0; c < p.input.columns.size(); ++c) {
    const auto e = static_cast<Eigen::Index>(c);
    int count = 0;
    for (const auto& k : tr.kicks) {
      count += k.kick.joint == e ? 1 : 0;
    }
    joints.push_back({{"name", p.input.columns[c]},
                      {"kicks", count},
                      {"rms_residual_rad", tr.rms_residual_rad[e]},
                      {"max_residual_rad", tr.max_residual_rad[e]},
                      {"max_change_before_rad", tr.max_change_before_rad[e]},
                      {"max_change_after_rad", tr.max_change_after_rad[e]}});
  }
  j["joints"] = joints;
  j["max_change_before_rad"] = tr.max_change_before_rad.maxCoeff();
  j["max_change_after_rad"] = tr.max_change_after_rad.maxCoeff();
  return j;
}

std::string title(const PrepareCliOptions& o, const host::traj::PreparedRecording& p) {
  const auto& tr = p.trajectory;
  return o.input + ": alpha = " + fmt(o.speedup) +
         ", N = " + std::to_string(tr.fit ? tr.fit->basis.size() : 0) +
         ", sigma^2 = " + fmt(o.sigma2_s2) + " s^2, " + std::to_string(tr.kicks.size()) + " kicks" +
         (o.no_kicks ? " (not superimposed)" : "") + (o.no_smooth ? ", unsmoothed" : "") +
         (o.loop ? ", looped" : "");
}

// --robot: the prepared trajectory against the robot's limits. A joint the
// robot lacks is bad input (exit 2); a limit crossed fails the job (exit 1).
std::optional<host::traj::LimitViolation> checkLimits(const PrepareCliOptions& o,
                                                      const host::traj::PreparedRecording& p) {
  const hal::RobotConfig robot = hal::loadRobotConfig(o.robot);
  std::vector<std::string> joints;
  for (const std::string& c : p.output.columns) {
    joints.push_back(host::jointName(c));
  }
  try {
    const auto check = host::traj::checkRobotLimits(
        joints, p.trajectory.t_s, p.trajectory.values_rad, robot, o.loop, o.accel_max_rad_s2);
    return check.first;
  } catch (const std::invalid_argument& e) {
    throw host::InputError(host::locate(o.input, 0, e.what()));
  }
}

int run(const PrepareCliOptions& o) {
  host::traj::PrepareOptions po;
  po.idle_threshold_rad = o.idle_threshold_deg * host::traj::kRadPerDeg;
  po.kick_threshold_rad = o.kick_threshold_deg * host::traj::kRadPerDeg;
  po.cycle_rate_hz = o.cycle_rate_hz;
  po.kernels_per_s = o.kernels_per_s;
  po.kernels = o.kernels;
  po.sigma2_s2 = o.sigma2_s2;
  po.speedup = o.speedup;
  po.output_rate_hz = o.rate_hz;
  po.from_s = o.from_s;
  po.to_s = o.to_s;
  po.loop = o.loop;
  po.loop_blend_s = o.loop_blend_s;
  po.kicks = !o.no_kicks;
  po.smooth = !o.no_smooth;

  const host::Recording in = host::readRecording(o.input);
  const host::traj::PreparedRecording p = host::traj::prepareRecording(in, o.input, po, o.resample);
  for (const std::string& w : p.trajectory.warnings) {
    std::cerr << "skillsynth prepare: warning: " << w << "\n";
  }
  if (!o.robot.empty()) {
    if (const auto v = checkLimits(o, p)) {
      const bool angle = v->quantity == "position";
      std::cerr << "skillsynth prepare: " << v->joint << " at t = " << fmt(v->t_s)
                << " s: " << v->quantity << " " << fmt(v->value)
                << (angle                       ? " rad"
                    : v->quantity == "velocity" ? " rad/s"
                                                : " rad/s^2")
                << " beyond the limit " << fmt(v->limit) << " of " << o.robot
                << "; nothing written\n";
      return kExitFailed;
    }
  }
  // Every output is complete before any appears: all are staged beside their
  // targets, then renamed together; an exception on the way removes them.
  base::StagedFiles files;
  files.stage(o.output, host::formatRecording(p.output));
  if (!o.kicks_out.empty()) {
    files.stage(o.kicks_out, host::traj::formatKicksCsv(p));
  }
  if (!o.plot.empty()) {
    host::traj::plotPreparedRecording(p, title(o, p), files.stagePath(o.plot));
  }
  files.commit();
  if (o.json) {
    std::cout << summaryJson(o, p).dump(2) << "\n";
  } else {
    printText(o, p);
  }
  return kExitOk;
}

const CommandRegistration kRegistration{
    "prepare", "crop, smooth (Gaussians, keeping the kicks), speed up and loop a recording",
    [](CLI::App& sub) {
      auto o = std::make_shared<PrepareCliOptions>();
      sub.add_option("input", o->input, "recording CSV (t, then <joint>_deg|_rad columns)")
          ->required();
      sub.add_option("-o,--output", o->output, "prepared recording CSV (same joints and units)")
          ->required();
      sub.add_option("--idle-threshold-deg", o->idle_threshold_deg,
                     "crop the trailing part where no joint changes more than this per cycle")
          ->check(CLI::Range(0.0, 360.0))
          ->capture_default_str();
      sub.add_option("--kick-threshold-deg", o->kick_threshold_deg,
                     "a change per cycle above this is a kick")
          ->check(CLI::Range(1e-6, 360.0))
          ->capture_default_str();
      sub.add_option("--cycle-rate", o->cycle_rate_hz,
                     "the thresholds are per cycle of this rate, Hz (the study's 30 Hz mocap), "
                     "whatever the recording's rate")
          ->check(CLI::Range(1e-3, host::traj::kMaxRateHz))
          ->capture_default_str();
      sub.add_option("--kernels-per-s", o->kernels_per_s,
                     "Gaussian kernels per second of the (cut, cropped) recording; N = "
                     "density x T (the study: 60 on 7.5 s)")
          ->check(CLI::Range(1e-3, host::traj::kMaxKernelsPerS))
          ->capture_default_str();
      sub.add_option("--kernels", o->kernels,
                     "number N of Gaussian kernels, whatever T (overrides --kernels-per-s)")
          ->check(CLI::Range(1, static_cast<int>(host::traj::kMaxKernels)));
      sub.add_option("--sigma2", o->sigma2_s2, "kernel width sigma^2, seconds squared")
          ->check(CLI::Range(1e-6, host::traj::kMaxSigma2S2))
          ->capture_default_str();
      sub.add_option("--speedup", o->speedup, "time-warp factor alpha (2.5: 7.5 s -> 3 s)")
          ->check(CLI::Range(host::traj::kMinSpeedup, host::traj::kMaxSpeedup))
          ->capture_default_str();
      sub.add_option("--rate", o->rate_hz, "output sample rate, Hz (default: the input rate)")
          ->check(CLI::Range(1e-3, host::traj::kMaxRateHz));
      sub.add_option("--from", o->from_s,
                     "keep the samples from this time on (seconds, the t column)");
      sub.add_option("--to", o->to_s, "keep the samples up to this time (seconds, the t column)");
      sub.add_option("--robot", o->robot,
                     "robot description (config/*.yaml): refuse (exit 1) a trajectory beyond its "
                     "joint position or velocity limits")
          ->check(CLI::ExistingFile);
      sub.add_option("--accel-max", o->accel_max_rad_s2,
                     "with --robot, also refuse accelerations above this, rad/s^2 (0: unchecked)")
          ->check(CLI::NonNegativeNumber);
      sub.add_flag("--loop", o->loop, "blend the end into the start for looped playback");
      sub.add_option("--loop-blend", o->loop_blend_s, "length of the loop blend, seconds")
          ->check(CLI::NonNegativeNumber)
          ->capture_default_str();
      sub.add_flag("--no-kicks", o->no_kicks, "do not superimpose the kicks (smoothing alone)");
      sub.add_flag("--no-smooth", o->no_smooth, "no smoothing: the raw tape, time-warped");
      sub.add_flag("--resample", o->resample,
                   "resample a non-uniform recording at its median interval first");
      sub.add_option("--kicks-out", o->kicks_out, "write the kicks found to this CSV");
      sub.add_option("--plot", o->plot, "draw original vs prepared to this PNG (gnuplot)");
      sub.add_flag("--json", o->json, "print the summary as one JSON object");
      return [o]() { return run(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
