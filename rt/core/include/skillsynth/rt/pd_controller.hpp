#pragma once
// PD law of one actuator on the joint side:
//   u = kp (q_des - q) + kd (qd_des - qd_f) + u_ff, saturated to +- current_max_a.

#include <algorithm>
#include <cmath>

#include "skillsynth/rt/joint_reference.hpp"

namespace skillsynth::rt {

struct PdGains {
  double kp_a_per_rad = 0.0;
  double kd_a_s_per_rad = 0.0;
};

class PdController {
 public:
  PdController() = default;
  /// `current_max_a` >= 0: the output saturates at +- this current.
  PdController(const PdGains& gains, double current_max_a) noexcept
      : gains_(gains), current_max_a_(current_max_a) {}

  /// RT. Commanded current, A, for `reference` given the measured position
  /// (rad) and filtered velocity (rad/s); saturated.
  [[nodiscard]] double currentA(const JointReference& reference, double position_rad,
                                double velocity_rad_s) const noexcept {
    const double u_a = gains_.kp_a_per_rad * (reference.position_rad - position_rad) +
                       gains_.kd_a_s_per_rad * (reference.velocity_rad_s - velocity_rad_s) +
                       reference.feedforward_a;
    return saturate(u_a, current_max_a_);
  }

  /// Clamps `current_a` to [-limit_a, limit_a]; NaN (which cannot come from
  /// validated inputs) becomes 0 so a defect upstream never reaches a DAC.
  [[nodiscard]] static double saturate(double current_a, double limit_a) noexcept {
    if (std::isnan(current_a)) {
      return 0.0;
    }
    return std::clamp(current_a, -limit_a, limit_a);
  }

  [[nodiscard]] const PdGains& gains() const noexcept { return gains_; }
  [[nodiscard]] double currentMaxA() const noexcept { return current_max_a_; }

 private:
  PdGains gains_{};
  double current_max_a_ = 0.0;
};

}  // namespace skillsynth::rt
