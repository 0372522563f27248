#pragma once
// Bounds the reference one actuator is asked to track: its velocity by
// limits.velocity_max_rad_s and its acceleration by
// limits.acceleration_max_rad_s2, whatever the stream or the enable ramp ask.
//
// The idea is libfranka's: a commanded trajectory must start where the robot
// is, at rest, and its derivatives must stay within the joint limits; its
// limitRate() differentiates the desired value against the last commanded
// one and clamps the derivative, one order after the other. Here, per cycle
// of period T, from the last limited position p and velocity v:
//   v_want = (r - p) / T                     reach the target this cycle ...
//   v_want = clamp(v_want, +-v_max)          ... no faster than v_max ...
//   |v_want - v_r| <= sqrt(2 a_max |r - p|)  ... and able to stop on r (v_r:
//                                            the target's own velocity)
//   v = clamp(v_want, v - a_max T, v + a_max T)
//   p = p + v T
// A reference within the limits passes unchanged (p == r exactly); a step
// (a hold-interpolated setpoint, the start of a ramp towards a far stream)
// becomes a velocity- and acceleration-bounded move. reset() starts from a
// measured position at rest, as after every enable.

#include <algorithm>
#include <cmath>

#include "skillsynth/rt/joint_reference.hpp"

namespace skillsynth::rt {

class ReferenceLimiter {
 public:
  ReferenceLimiter() = default;
  /// `velocity_max_rad_s`, `acceleration_max_rad_s2` > 0; `period_s` > 0.
  ReferenceLimiter(double velocity_max_rad_s, double acceleration_max_rad_s2,
                   double period_s) noexcept
      : v_max_(velocity_max_rad_s), a_max_(acceleration_max_rad_s2), period_s_(period_s) {}

  /// RT. Starts at `position_rad`, at rest.
  void reset(double position_rad) noexcept {
    position_rad_ = position_rad;
    velocity_rad_s_ = 0.0;
  }

  /// RT. One cycle towards `target`; returns the limited reference (its
  /// velocity is the limited one; the feed-forward passes). `limited` is set
  /// when the target was not reached this cycle.
  [[nodiscard]] JointReference step(const JointReference& target, bool& limited) noexcept {
    const double error_rad = target.position_rad - position_rad_;
    const double dv = a_max_ * period_s_;
    // Braking relative to the target's own motion: a stream that moves
    // smoothly passes, a step is approached so that it can stop on it.
    const double v_target = std::clamp(target.velocity_rad_s, -v_max_, v_max_);
    const double v_stop = std::sqrt(2.0 * a_max_ * std::abs(error_rad));
    const double v_want = std::clamp(error_rad / period_s_, std::max(-v_max_, v_target - v_stop),
                                     std::min(v_max_, v_target + v_stop));
    // The last small step onto the target: within one acceleration step of
    // the stream's own velocity, land exactly.
    const double v_new = std::clamp(v_want, velocity_rad_s_ - dv, velocity_rad_s_ + dv);
    const bool reaches = std::abs(error_rad) <= std::abs(v_new) * period_s_ + 1e-12 &&
                         std::abs(error_rad / period_s_) <= v_max_ &&
                         std::abs(error_rad / period_s_ - velocity_rad_s_) <= dv;
    if (reaches) {
      // The limiter's own velocity is the step it took; the PD gets the
      // stream's velocity (bounded) as its feed-forward.
      velocity_rad_s_ = error_rad / period_s_;
      position_rad_ = target.position_rad;
      limited = false;
      return {position_rad_, std::clamp(target.velocity_rad_s, -v_max_, v_max_),
              target.feedforward_a};
    }
    velocity_rad_s_ = v_new;
    position_rad_ += v_new * period_s_;
    limited = true;
    return {position_rad_, velocity_rad_s_, target.feedforward_a};
  }

  [[nodiscard]] double positionRad() const noexcept { return position_rad_; }
  [[nodiscard]] double velocityRadS() const noexcept { return velocity_rad_s_; }

 private:
  double v_max_ = 0.0;
  double a_max_ = 0.0;
  double period_s_ = 0.0;
  double position_rad_ = 0.0;
  double velocity_rad_s_ = 0.0;
};

}  // namespace skillsynth::rt
