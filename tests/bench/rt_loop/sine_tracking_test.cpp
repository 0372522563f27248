// A 30 Hz setpoint stream of a sine is tracked with a stated RMS error.
//
// Stated bound, from the linear model of the loop (step_response_test.cpp):
// with velocity feed-forward the loop from reference to joint is
//   G(s) = K (kp + kd s) / (J s^2 + (b + K kd) s + K kp),
// and linear interpolation plays the stream one setpoint late (d = 1/30 s),
// so the error against the true sine of amplitude A at w is
//   RMS = A |1 - G(jw) e^{-jwd}| / sqrt(2).
// For A = 0.2 rad, 0.5 Hz that is about 0.026 rad (mostly the 33 ms delay of
// linear interpolation, then the back-EMF damping the PD leaves uncompensated).
// The test allows 1.25x the model plus 1 mrad (encoder quantum 0.12 mrad,
// 30 Hz/500 Hz phase jitter of the stream).

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>

#include "bench_rig.hpp"

namespace skillsynth::rt::bench {
namespace {

constexpr double kAmplitudeRad = 0.2;
constexpr double kFrequencyHz = 0.5;
constexpr double kBaseRad = 0.1;  // keeps base +- A inside every Gifu joint's limits

double modelRmsRad(const BenchRig& rig, hal::mock::MockHardware& hw, std::size_t i) {
  const hal::mock::ActuatorPlantParams& p = hw.plantParams(i);
  const hal::ActuatorConfig& a = rig.config().actuators[i];
  const double g = a.output.units_per_amp * p.amplifier_gain_v_per_v / p.winding_resistance_ohm;
  const double n = p.gear_ratio;
  const double k = n * p.torque_constant_nm_per_a * g;
  const double b = p.viscous_nm_s_per_rad + n * n * p.torque_constant_nm_per_a *
                                                p.back_emf_v_s_per_rad / p.winding_resistance_ohm;
  const double w = 2.0 * std::numbers::pi * kFrequencyHz;
  const std::complex<double> s(0.0, w);
  const std::complex<double> gain =
      k * (a.gains.kp_a_per_rad + a.gains.kd_a_s_per_rad * s) /
      (p.inertia_kg_m2 * s * s + (b + k * a.gains.kd_a_s_per_rad) * s + k * a.gains.kp_a_per_rad);
  const double d = 1.0 / 30.0;
  return kAmplitudeRad * std::abs(1.0 - gain * std::exp(-s * d)) / std::sqrt(2.0);
}

TEST(BenchSine, ThirtyHertzSineStreamIsTrackedWithinTheStatedRmsError) {
  BenchRig rig(InterpolationMode::kLinear);
  const std::size_t n = rig.joints();
  hal::JointVector base{};
  for (std::size_t i = 0; i < n; ++i) {
    base[i] = kBaseRad;
  }
  rig.enableAt(base);

  const double w = 2.0 * std::numbers::pi * kFrequencyHz;
  const std::int64_t t0 = rig.nextCycleNs();
  std::vector<double> sum_sq(n, 0.0);
  std::size_t samples = 0;
  constexpr double kSettleS = 1.0;  // the start of the sine is a velocity step: let it pass
  rig.stream(
      5.0,
      [&](double t, hal::JointVector& q, hal::JointVector& qd) {
        for (std::size_t i = 0; i < n; ++i) {
          q[i] = kBaseRad + kAmplitudeRad * std::sin(w * t);
          qd[i] = kAmplitudeRad * w * std::cos(w * t);
        }
      },
      [&](const StateSample& s) {
        ASSERT_EQ(s.state, SafetyState::kEnabled);
        const double t = static_cast<double>(s.stamp_ns - t0) * 1e-9;
        if (t < kSettleS) {
          return;
        }
        for (std::size_t i = 0; i < n; ++i) {
          const double e = kBaseRad + kAmplitudeRad * std::sin(w * t) - s.position_rad[i];
          sum_sq[i] += e * e;
        }
        ++samples;
      });
  ASSERT_GT(samples, 1500U);
  for (std::size_t i = 0; i < n; ++i) {
    const double rms = std::sqrt(sum_sq[i] / static_cast<double>(samples));
    const double model = modelRmsRad(rig, rig.hardware(), i);
    const double bound = 1.25 * model + 1e-3;
    std::printf(
        "%-11s sine 0.2 rad 0.5 Hz, 30 Hz stream, linear: RMS %.4f rad (model %.4f, "
        "bound %.4f)\n",
        rig.config().actuators[i].name.c_str(), rms, model, bound);
    EXPECT_LE(rms, bound) << rig.config().actuators[i].name;
    // Not vacuous: the error is of the model's order, not zero.
    EXPECT_GE(rms, 0.5 * model) << rig.config().actuators[i].name;
  }
}

}  // namespace
}  // namespace skillsynth::rt::bench
