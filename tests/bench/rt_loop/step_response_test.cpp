// A step on every Gifu joint at once settles within the time its gains imply,
// with no more overshoot than the description's max_overshoot_rad.
//
// The bound, per actuator, from the continuous model of the PD loop on the
// voltage-driven motor (hal/mock/actuator_plant.hpp, config/gifu_hand.yaml):
//   K = N kt g            joint torque per commanded ampere, g = units_per_amp * amp_gain / R
//   b = b_v + N^2 kt ke / R
//   J q'' + (b + K kd) q' + K kp q = K kp q_des
// t_model = the 2 % settling time of that second-order step response
// (computed numerically below; 0.117 s for the nominal critically damped
// gains). The loop adds what the model leaves out: the 50 Hz velocity filter
// (3.2 ms time constant), one period of sampling delay and Coulomb friction,
// so the test allows 1.3 t_model + 5 periods.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "bench_rig.hpp"

namespace skillsynth::rt::bench {
namespace {

struct PdModel {
  double j;   // kg m^2
  double b;   // N m s/rad
  double k;   // N m/A
  double kp;  // A/rad
  double kd;  // A s/rad
};

PdModel modelOf(const BenchRig& rig, hal::mock::MockHardware& hw, std::size_t i) {
  const hal::mock::ActuatorPlantParams& p = hw.plantParams(i);
  const hal::ActuatorConfig& a = rig.config().actuators[i];
  const double g = a.output.units_per_amp * p.amplifier_gain_v_per_v / p.winding_resistance_ohm;
  const double n = p.gear_ratio;
  return PdModel{p.inertia_kg_m2,
                 p.viscous_nm_s_per_rad + n * n * p.torque_constant_nm_per_a *
                                              p.back_emf_v_s_per_rad / p.winding_resistance_ohm,
                 n * p.torque_constant_nm_per_a * g, a.gains.kp_a_per_rad, a.gains.kd_a_s_per_rad};
}

/// 2 % settling time of the model's unit step, s (fine fixed-step integration).
double settlingTimeS(const PdModel& m) {
  constexpr double kDt = 1e-5;
  double q = 0.0;
  double qd = 0.0;
  double last_outside = 0.0;
  for (double t = 0.0; t < 1.0; t += kDt) {
    const double qdd = (m.k * m.kp * (1.0 - q) - (m.b + m.k * m.kd) * qd) / m.j;
    qd += kDt * qdd;
    q += kDt * qd;
    if (std::fabs(1.0 - q) > 0.02) {
      last_outside = t;
    }
  }
  return last_outside;
}

TEST(BenchStep, EveryJointSettlesWithinTheGainBoundAndBarelyOvershoots) {
  BenchRig rig(InterpolationMode::kHold);
  const std::size_t n = rig.joints();
  ASSERT_EQ(n, 16U);
  constexpr double kStepRad = 0.2;  // kp * step = 0.32 A: inside the 0.5 A limit, no saturation
  hal::JointVector base{};
  rig.enableAt(base);

  hal::JointVector target{};
  for (std::size_t i = 0; i < n; ++i) {
    target[i] = base[i] + kStepRad;
  }
  std::vector<std::int64_t> step_ns(n, -1);
  std::vector<std::int64_t> last_outside_ns(n, -1);
  std::vector<double> overshoot_rad(n, 0.0);
  rig.stream(
      1.0, [&](double, hal::JointVector& q, hal::JointVector&) { q = target; },
      [&](const StateSample& s) {
        ASSERT_EQ(s.state, SafetyState::kEnabled);
        for (std::size_t i = 0; i < n; ++i) {
          if (step_ns[i] < 0 && std::fabs(s.reference_rad[i] - target[i]) < 1e-9) {
            step_ns[i] = s.stamp_ns;  // the cycle the step reached the PD
          }
          if (step_ns[i] < 0) {
            continue;
          }
          const double e = s.position_rad[i] - target[i];
          if (std::fabs(e) > 0.02 * kStepRad) {
            last_outside_ns[i] = s.stamp_ns;
          }
          overshoot_rad[i] = std::max(overshoot_rad[i], e);
        }
      });

  for (std::size_t i = 0; i < n; ++i) {
    const PdModel m = modelOf(rig, rig.hardware(), i);
    const double t_model = settlingTimeS(m);
    const double bound_s = 1.3 * t_model + 5.0 * static_cast<double>(rig.config().period_ns) * 1e-9;
    ASSERT_GE(step_ns[i], 0) << "step never reached actuator " << i;
    const double settle_s = static_cast<double>(last_outside_ns[i] - step_ns[i]) * 1e-9;
    std::printf(
        "%-10s wn %5.1f rad/s zeta %.2f: model 2%% settling %.3f s, bound %.3f s, "
        "measured %.3f s, overshoot %.4f rad\n",
        rig.config().actuators[i].name.c_str(), std::sqrt(m.k * m.kp / m.j),
        (m.b + m.k * m.kd) / (2.0 * std::sqrt(m.k * m.kp * m.j)), t_model, bound_s, settle_s,
        overshoot_rad[i]);
    EXPECT_LE(settle_s, bound_s) << rig.config().actuators[i].name;
    EXPECT_LE(overshoot_rad[i], rig.config().max_overshoot_rad) << rig.config().actuators[i].name;
    // Settled means settled: the true joint ends within the band too.
    EXPECT_NEAR(rig.hardware().truePositionRad(i), target[i], 0.02 * kStepRad);
  }
}

}  // namespace
}  // namespace skillsynth::rt::bench
