#include "skillsynth/host/physics/swap_detector.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace skillsynth::host::physics {
namespace {

constexpr double kPi = std::numbers::pi;

double wrapToPi(double a) {
  return std::remainder(a, 2.0 * kPi);
}

}  // namespace

SwapCount countSwaps(const std::vector<BallSample>& trace, double t_from_s,
                     const SwapDetectorOptions& options) {
  SwapCount out;
  bool have_angle = false;
  double phi0 = 0.0;
  double phi = 0.0;       // unwrapped
  double raw_last = 0.0;  // last wrapped angle
  double best_pos = 0.0;  // largest phi - phi0 reached
  double best_neg = 0.0;  // largest phi0 - phi reached
  int pos_count = 0;
  int neg_count = 0;
  double t_first = 0.0;
  double t_last = 0.0;
  bool started = false;
  for (const BallSample& s : trace) {
    if (s.t_s < t_from_s) {
      continue;
    }
    if (!started) {
      started = true;
      t_first = s.t_s;
    }
    t_last = s.t_s;
    const bool in_a = options.workspace.contains(s.a);
    const bool in_b = options.workspace.contains(s.b);
    if (!in_a || !in_b) {
      out.dropped = true;
      out.drop_t_s = s.t_s;
      out.dropped_ball = in_a ? 1 : 0;
      out.drop_position_m = in_a ? s.b : s.a;
      break;
    }
    const double dx = s.b[0] - s.a[0];
    const double dy = s.b[1] - s.a[1];
    if (std::hypot(dx, dy) < options.min_separation_m) {
      continue;  // no angle: hold
    }
    const double raw = std::atan2(dy, dx);
    if (!have_angle) {
      have_angle = true;
      phi0 = phi = raw_last = raw;
      continue;
    }
    phi += wrapToPi(raw - raw_last);  // the short way round
    raw_last = raw;
    const double turn = phi - phi0;
    best_pos = std::max(best_pos, turn);
    best_neg = std::max(best_neg, -turn);
    // Half-turn k counts once the turn has gone hysteresis past k * pi.
    const int new_pos =
        best_pos >= kPi + options.hysteresis_rad
            ? static_cast<int>(std::floor((best_pos - options.hysteresis_rad) / kPi))
            : 0;
    const int new_neg =
        best_neg >= kPi + options.hysteresis_rad
            ? static_cast<int>(std::floor((best_neg - options.hysteresis_rad) / kPi))
            : 0;
    if (out.direction == 0) {
      if (new_pos > 0) {
        out.direction = 1;
      } else if (new_neg > 0) {
        out.direction = -1;
      }
    }
    const int main_new = out.direction >= 0 ? new_pos : new_neg;
    const int main_old = out.direction >= 0 ? pos_count : neg_count;
    for (int k = main_old + 1; k <= main_new; ++k) {
      out.events.push_back(SwapEvent{s.t_s, k});
    }
    pos_count = std::max(pos_count, new_pos);
    neg_count = std::max(neg_count, new_neg);
    out.net_turn_rad = turn;
  }
  out.swaps = out.direction >= 0 ? pos_count : neg_count;
  out.reverse_swaps = out.direction >= 0 ? neg_count : pos_count;
  const double span = (out.dropped ? out.drop_t_s : t_last) - t_first;
  out.swaps_per_minute = span > 0.0 ? 60.0 * out.swaps / span : 0.0;
  if (out.events.size() >= 2) {
    out.mean_period_s = (out.events.back().t_s - out.events.front().t_s) /
                        static_cast<double>(out.events.size() - 1);
  }
  return out;
}

const char* dropSide(const hal::mujoco::Vec3& p, const HandWorkspace& w) {
  if (p[0] > w.half_width_m) {
    return "index";
  }
  if (p[0] < -w.half_width_m) {
    return "little";
  }
  if (p[1] > w.y_max_m) {
    return "fingertips";
  }
  if (p[1] < w.y_min_m) {
    return "wrist";
  }
  if (p[2] < w.z_min_m) {
    return "below";
  }
  if (p[2] > w.z_max_m) {
    return "above";
  }
  return "inside";
}

}  // namespace skillsynth::host::physics
