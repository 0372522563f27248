#include "skillsynth/host/physics/swap_suite.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/traj/prepare_recording.hpp"

namespace skillsynth::host::physics {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string formatAlpha(double alpha) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", alpha);
  return buffer;
}

std::string formatNumber(const char* format, double value) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

}  // namespace

std::string describeConditions(const RunConditions& c) {
  std::vector<std::string> parts;
  const auto scale = [&parts](const char* what, double s) {
    if (s != 1.0) {
      parts.push_back(std::string(what) + " x" + formatNumber("%g", s));
    }
  };
  if (!c.ball_kind.empty()) {
    parts.push_back("ball " + c.ball_kind);
  }
  const char* const ball_names[2] = {"a", "b"};
  std::string offsets;
  for (std::size_t b = 0; b < c.ball_start_offset_m.size(); ++b) {
    const hal::mujoco::Vec3& o = c.ball_start_offset_m[b];
    for (std::size_t k = 0; k < 3; ++k) {
      if (o[k] != 0.0) {
        offsets += std::string(offsets.empty() ? "balls " : ", ") + ball_names[b] + " " +
                   formatNumber("%+.3g", o[k] * 1e3) + " mm " + "xyz"[k];
      }
    }
  }
  if (!offsets.empty()) {
    parts.push_back(offsets);
  }
  scale("ball radius", c.scene.ball_radius_scale);
  scale("ball mass", c.scene.ball_mass_scale);
  scale("ball friction", c.scene.ball_friction_scale);
  if (c.scene.extra_tilt_rad != 0.0) {
    parts.push_back("tilt " + formatNumber("%+.3g", c.scene.extra_tilt_rad / kDeg) + " deg");
  }
  scale("Kp", c.kp_scale);
  scale("Kd", c.kd_scale);
  if (parts.empty()) {
    return "nominal";
  }
  std::string out;
  for (const std::string& part : parts) {
    out += (out.empty() ? "" : "; ") + part;
  }
  return out;
}

std::vector<Perturbation> nominalSuite() {
  return {Perturbation{"nominal", RunConditions{}}};
}

std::vector<Perturbation> perturbationSuite(int count, int variant) {
  if (count < 1 || count > kMaxSuite) {
    throw std::invalid_argument("--suite: 1.." + std::to_string(kMaxSuite) +
                                " perturbations, got " + std::to_string(count));
  }
  // The second suite: other magnitudes and directions of the same kinds.
  const double v = variant > 0 ? 0.6 : 1.0;
  const double flip = variant > 0 ? -1.0 : 1.0;
  std::vector<Perturbation> all;
  const auto add = [&all](const std::string& name, const RunConditions& c) {
    all.push_back(Perturbation{name, c});
  };
  RunConditions c;
  c.ball_start_offset_m = {hal::mujoco::Vec3{0.004 * v * flip, 0.0, 0.0},
                           hal::mujoco::Vec3{0.004 * v * flip, 0.0, 0.0}};
  add("balls_shifted_x", c);
  c = {};
  c.ball_start_offset_m = {hal::mujoco::Vec3{0.0, 0.006 * v * flip, 0.0},
                           hal::mujoco::Vec3{0.0, -0.006 * v * flip, 0.0}};
  add("balls_staggered_y", c);
  c = {};
  c.ball_kind = "coated_metal";
  add("ball_coated_metal", c);
  c = {};
  c.ball_kind = "large_metal";
  add("ball_large_metal", c);
  c = {};
  c.ball_kind = "styrofoam";
  add("ball_styrofoam", c);
  c = {};
  c.scene.ball_radius_scale = 1.0 + 0.08 * v * flip;
  add("ball_radius", c);
  c = {};
  c.scene.ball_mass_scale = 1.0 + 1.0 * v;
  add("ball_mass", c);
  c = {};
  c.scene.ball_friction_scale = 1.0 - 0.4 * v;
  add("ball_friction_low", c);
  c = {};
  c.scene.ball_friction_scale = 1.0 + 0.6 * v;
  add("ball_friction_high", c);
  c = {};
  c.scene.extra_tilt_rad = 3.0 * kDeg * v;
  add("tilt_plus", c);
  c = {};
  c.scene.extra_tilt_rad = -3.0 * kDeg * v;
  add("tilt_minus", c);
  c = {};
  c.kp_scale = 1.0 + 0.2 * v;
  add("kp_plus_20", c);
  c = {};
  c.kp_scale = 1.0 - 0.2 * v;
  add("kp_minus_20", c);
  c = {};
  c.kd_scale = 1.0 + 0.2 * v;
  add("kd_plus_20", c);
  c = {};
  c.kd_scale = 1.0 - 0.2 * v;
  add("kd_minus_20", c);
  c = {};
  c.scene.ball_radius_scale = 1.0 - 0.05 * v * flip;
  c.scene.extra_tilt_rad = 2.0 * kDeg * v * flip;
  c.kp_scale = 1.0 - 0.1 * v;
  add("combined", c);
  all.resize(static_cast<std::size_t>(count));
  return all;
}

std::vector<TapeCondition> studyConditions(const std::vector<double>& alphas) {
  std::vector<TapeCondition> out;
  TapeCondition raw{"raw", {}};
  raw.prepare.smooth = false;
  raw.prepare.loop = true;
  out.push_back(raw);
  TapeCondition no_kicks{"smooth_no_kicks", {}};
  no_kicks.prepare.kicks = false;
  no_kicks.prepare.loop = true;
  out.push_back(no_kicks);
  TapeCondition kicks{"smooth_kicks", {}};
  kicks.prepare.loop = true;
  out.push_back(kicks);
  for (const double a : alphas) {
    out.push_back(preparedCondition(a));
  }
  return out;
}

TapeCondition preparedCondition(double alpha) {
  TapeCondition c{"speedup_" + formatAlpha(alpha), {}};
  c.prepare.loop = true;
  c.prepare.speedup = alpha;
  return c;
}

ActuatorTape prepareForBench(const Recording& tape, const std::string& name,
                             const TapeCondition& condition, const hal::RobotConfig& robot) {
  const traj::PreparedRecording prepared =
      traj::prepareRecording(tape, name, condition.prepare, false);
  return actuatorTape(prepared.output, robot, name + " (" + condition.name + ")");
}

RunConditions seededConditions(const Perturbation& p, int seed) {
  RunConditions c = p.conditions;
  c.seed = static_cast<std::uint64_t>(seed);
  // Seeds also move the balls' start by up to 1 mm, so repeated runs of one
  // perturbation are different runs of a chaotic system.
  const double dx = 0.001 * std::sin(1.7 * seed);
  const double dy = 0.001 * std::cos(2.3 * seed);
  c.ball_start_offset_m[0][0] += dx;
  c.ball_start_offset_m[1][1] += dy;
  return c;
}

int requiredSwaps(int reference_swaps) {
  return std::max(1, reference_swaps / 2 + 1);
}

ConditionScore scoreCondition(const BenchModel& model, const ActuatorTape& tape,
                              const std::string& condition_name,
                              const std::vector<Perturbation>& suite, int seeds,
                              const RunOptions& options, bool keep_trace_of_first, int first_seed) {
  if (first_seed < 1) {
    throw std::invalid_argument("scoreCondition: first seed " + std::to_string(first_seed) +
                                " is below 1");
  }
  ConditionScore score;
  score.condition = condition_name;
  score.perturbations = static_cast<int>(suite.size());
  double spm = 0.0;
  double rms = 0.0;
  const bool nominal_only = suite.size() == 1 && suite.front().name == "nominal";
  if (!nominal_only) {
    const RunResult reference =
        runBench(model, tape, seededConditions(nominalSuite().front(), 1), options);
    score.reference_swaps = countSwaps(reference.trace, 0.0).swaps;
    score.required_swaps = requiredSwaps(score.reference_swaps);
    score.simulated_s += reference.simulated_s;
    score.wall_s += reference.wall_s;
    score.cpu_s += reference.cpu_s;
  }
  for (const Perturbation& p : suite) {
    bool all_clean = true;
    for (int s = first_seed; s < first_seed + seeds; ++s) {
      const RunConditions c = seededConditions(p, s);
      RunScore r;
      r.perturbation = p.name;
      r.conditions = describeConditions(c);
      r.seed = c.seed;
      r.run = runBench(model, tape, c, options);
      r.count = countSwaps(r.run.trace, 0.0);
      if (nominal_only && s == first_seed) {
        score.reference_swaps = r.count.swaps;
        score.required_swaps = requiredSwaps(score.reference_swaps);
      }
      r.required_swaps = score.required_swaps;
      if (!(keep_trace_of_first && score.runs.empty())) {
        r.run.trace.clear();
        r.run.trace.shrink_to_fit();
      }
      score.swaps += r.count.swaps;
      score.drops += r.count.dropped ? 1 : 0;
      score.clean_runs += r.clean() ? 1 : 0;
      all_clean = all_clean && r.clean();
      spm += r.count.swaps_per_minute;
      rms += r.run.tracking_rms_rad;
      score.tracking_max_rad = std::max(score.tracking_max_rad, r.run.tracking_max_rad);
      score.simulated_s += r.run.simulated_s;
      score.wall_s += r.run.wall_s;
      score.cpu_s += r.run.cpu_s;
      score.runs.push_back(std::move(r));
    }
    score.clean_perturbations += all_clean ? 1 : 0;
  }
  const auto n = static_cast<double>(std::max<std::size_t>(1, score.runs.size()));
  score.swaps_per_minute = spm / n;
  score.tracking_rms_rad = rms / n;
  return score;
}

}  // namespace skillsynth::host::physics
