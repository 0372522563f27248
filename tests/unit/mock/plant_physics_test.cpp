// Plant physics against closed-form solutions of the actuator's ODE
//   J qdd = N kt (V - ke N qd) / R - b qd - f_c sign(qd).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "skillsynth/hal/mock/mock_hardware.hpp"
#include "test_plant.hpp"

namespace skillsynth::hal::mock {
namespace {

using test::freeConfig;
using test::outputForStallTorque;
using test::runCycles;
using test::testConfig;

constexpr double kPeriodS = 0.002;

struct Analytic {
  double inertia;  // J
  double b_total;  // b + N^2 kt ke / R
  double b_viscous;
  double coulomb;
  double torque_per_volt;  // N kt / R
};

Analytic analyticOf(const ActuatorConfig& a) {
  const PlantConfig& p = a.plant;
  const double n = a.encoder.gear_ratio;
  Analytic x{};
  x.inertia = p.link_inertia_kg_m2 + n * n * p.rotor_inertia_kg_m2;
  x.b_viscous = p.viscous_nm_s_per_rad;
  x.b_total = p.viscous_nm_s_per_rad + n * n * p.torque_constant_nm_per_a * p.back_emf_v_s_per_rad /
                                           p.winding_resistance_ohm;
  x.coulomb = p.coulomb_nm;
  x.torque_per_volt = n * p.torque_constant_nm_per_a / p.winding_resistance_ohm;
  return x;
}

TEST(PlantPhysics, LumpedParametersFollowFromConfig) {
  const RobotConfig config = testConfig();
  MockHardware mock(config, MockOptions{});
  const ActuatorPlantParams& p = mock.plantParams(0);
  EXPECT_DOUBLE_EQ(p.inertia_kg_m2, 4e-4 + 10.0 * 10.0 * 1e-6);  // link + N^2 rotor
  EXPECT_DOUBLE_EQ(p.stop_max_rad, 1.1);                         // limit + default margin
  EXPECT_DOUBLE_EQ(p.stop_min_rad, -1.1);
  // Stall torque at full output 10 V: 10 * 0.01 * 10 / 10 = 0.1 N m, 1 mrad deep.
  EXPECT_NEAR(p.stop_stiffness_nm_per_rad, 0.1 / 1e-3, 1e-9);
  EXPECT_DOUBLE_EQ(mock.substepS(), 0.0002);
}

// Steady state of the ODE: N kt (V - ke N w) / R = b w + f_c, so
//   w_ss = (N kt V / R - f_c) / (b + N^2 kt ke / R).
TEST(PlantPhysics, SteadyStateVelocityUnderConstantVoltageIsAnalytic) {
  const RobotConfig config = freeConfig();
  const Analytic x = analyticOf(config.actuators[0]);
  const double volts = 1.0;
  const double w_ss = (x.torque_per_volt * volts - x.coulomb) / x.b_total;
  EXPECT_NEAR(w_ss, 4.0, 1e-12);  // (0.01 - 0.002) / 2e-3

  MockHardware mock(config, MockOptions{});
  mock.start();
  const double tau_s = x.inertia / x.b_total;  // 0.25 s
  const auto cycles = static_cast<std::size_t>(15.0 * tau_s / kPeriodS);
  (void)runCycles(mock, volts, cycles);
  const double w = mock.trueVelocityRadS(0);
  std::printf("steady state: w = %.9f rad/s, analytic %.9f, rel err %.2e\n", w, w_ss,
              std::abs(w - w_ss) / w_ss);
  EXPECT_NEAR(w, w_ss, 1e-5 * w_ss);
  // The current at that speed is what the back-EMF leaves: (V - ke N w) / R.
  const double i_ss = (volts - 0.01 * 10.0 * w_ss) / 10.0;
  EXPECT_NEAR(i_ss, 0.06, 1e-12);
  EXPECT_NEAR(mock.trueCurrentA(0), i_ss, 1e-7);
  // ... and the torque it makes balances friction exactly.
  EXPECT_NEAR(10.0 * 0.01 * i_ss, 1e-3 * w_ss + 2e-3, 1e-12);
}

// The rise from rest is first order with tau = J / b_total:
//   w(t) = w_ss (1 - exp(-t / tau)).
TEST(PlantPhysics, RiseFromRestFollowsMechanicalTimeConstant) {
  const RobotConfig config = freeConfig();
  const Analytic x = analyticOf(config.actuators[0]);
  const double volts = 1.0;
  const double w_ss = (x.torque_per_volt * volts - x.coulomb) / x.b_total;
  const double tau_s = x.inertia / x.b_total;
  MockHardware mock(config, MockOptions{});
  mock.start();
  double worst_rel = 0.0;
  for (int k = 1; k <= 500; ++k) {  // 1 s = 4 tau
    (void)runCycles(mock, volts, 1);
    const double t = k * kPeriodS;
    const double expected = w_ss * (1.0 - std::exp(-t / tau_s));
    worst_rel = std::max(worst_rel, std::abs(mock.trueVelocityRadS(0) - expected) / expected);
    // q(t) = w_ss (t - tau (1 - exp(-t / tau)))
    const double q = w_ss * (t - tau_s * (1.0 - std::exp(-t / tau_s)));
    ASSERT_NEAR(mock.truePositionRad(0), q, 1e-9 * std::max(q, 1e-3)) << "cycle " << k;
  }
  std::printf("rise: worst relative velocity error over 1 s = %.2e\n", worst_rel);
  // The free linear part is integrated exactly: only rounding remains (backward
  // Euler would be off by ~h / (2 tau) = 4e-4 here).
  EXPECT_LT(worst_rel, 1e-9);
}

// Sub-steps resolve Coulomb events only: without Coulomb friction the motion
// is linear and every sub-step count gives the exact answer; with it, the
// stick/reversal instants land on sub-step boundaries.
TEST(PlantPhysics, SubstepCountMattersOnlyAtCoulombEvents) {
  for (const double coulomb_nm : {0.0, 2e-3}) {
    RobotConfig config = freeConfig();
    config.actuators[0].plant.coulomb_nm = coulomb_nm;
    MockOptions coarse;
    coarse.substeps = 10;
    MockOptions fine;
    fine.substeps = 200;
    MockHardware a(config, coarse);
    MockHardware b(config, fine);
    a.start();
    b.start();
    OutputFrame out;
    out.actuator_count = 1;
    double worst_rad = 0.0;
    for (int k = 0; k < 1000; ++k) {  // 2 s of a 2 Hz sine: reversals every 0.25 s
      out.output[0] = 0.5 * std::sin(2.0 * 3.14159265358979 * 2.0 * k * kPeriodS);
      ASSERT_EQ(a.writeFromRt(out), HalStatus::kOk);
      ASSERT_EQ(b.writeFromRt(out), HalStatus::kOk);
      worst_rad = std::max(worst_rad, std::abs(a.truePositionRad(0) - b.truePositionRad(0)));
    }
    std::printf("coulomb %.0e N m: 10 vs 200 sub-steps differ by at most %.3e rad\n", coulomb_nm,
                worst_rad);
    EXPECT_LT(worst_rad, coulomb_nm == 0.0 ? 1e-12 : 1e-4);
  }
}

TEST(PlantPhysics, StaticFrictionHoldsBelowCoulombTorque) {
  const RobotConfig config = freeConfig();
  const double fc = config.actuators[0].plant.coulomb_nm;
  MockOptions options;
  options.initial_position_rad[0] = 0.3;
  for (const double sign : {1.0, -1.0}) {
    MockHardware mock(config, options);
    mock.start();
    const SensorFrame first = runCycles(mock, 0.0, 0);
    const SensorFrame last =
        runCycles(mock, sign * outputForStallTorque(config.actuators[0], 0.9 * fc), 1000);
    // Exactly at rest: no creep, no chattering, the counter never moves.
    EXPECT_EQ(mock.trueVelocityRadS(0), 0.0);
    EXPECT_EQ(mock.truePositionRad(0), 0.3);
    EXPECT_EQ(last.encoder_counts[0], first.encoder_counts[0]);
  }
}

TEST(PlantPhysics, BreaksAwayAboveCoulombTorque) {
  const RobotConfig config = freeConfig();
  const Analytic x = analyticOf(config.actuators[0]);
  MockHardware mock(config, MockOptions{});
  mock.start();
  (void)runCycles(mock, -outputForStallTorque(config.actuators[0], 1.1 * x.coulomb), 6000);
  // Net torque 0.1 f_c against the total damping.
  EXPECT_NEAR(mock.trueVelocityRadS(0), -0.1 * x.coulomb / x.b_total, 1e-6);
}

TEST(PlantPhysics, HardStopHoldsJointNearLimitPlusMargin) {
  const RobotConfig config = testConfig();
  const ActuatorPlantParams params = MockHardware(config, MockOptions{}).plantParams(0);
  const double k = params.stop_stiffness_nm_per_rad;
  const double fc = params.coulomb_nm;
  const double stall_nm = 0.1;  // 10 * 0.01 * 10 V / 10 ohm
  for (const double sign : {1.0, -1.0}) {
    MockHardware mock(config, MockOptions{});
    mock.start();
    double deepest_rad = 0.0;
    for (int cycle = 0; cycle < 2500; ++cycle) {
      (void)runCycles(mock, sign * 10.0, 1);
      deepest_rad = std::max(deepest_rad, sign * mock.truePositionRad(0) - 1.1);
    }
    const double penetration_rad = sign * mock.truePositionRad(0) - 1.1;
    std::printf("hard stop (%+.0f): final penetration %.6f rad, deepest %.6f rad\n", sign,
                penetration_rad, deepest_rad);
    // At rest the stop spring balances the stall torque up to static friction
    // (approached asymptotically from the deep side after the rebound).
    EXPECT_LT(std::abs(mock.trueVelocityRadS(0)), 1e-9);
    EXPECT_GE(penetration_rad, (stall_nm - fc) / k - 1e-9);
    EXPECT_LE(penetration_rad, (stall_nm + fc) / k + 1e-9);
    // The impact at ~18 rad/s overshoots a little, critically damped.
    EXPECT_LT(deepest_rad, 0.03);
  }
}

// Undriven (output 0, amplifier alive: the winding short-circuits the back-EMF)
// the kinetic energy 1/2 J w^2 decays, w(t) = w0 exp(-t b_total / J).
TEST(PlantPhysics, UndrivenJointWithViscousFrictionDecays) {
  RobotConfig config = freeConfig();
  config.actuators[0].plant.coulomb_nm = 0.0;
  const Analytic x = analyticOf(config.actuators[0]);
  MockOptions options;
  options.initial_velocity_rad_s[0] = 5.0;
  MockHardware mock(config, options);
  mock.start();
  double energy_j = 0.5 * x.inertia * 25.0;
  for (int k = 1; k <= 500; ++k) {
    (void)runCycles(mock, 0.0, 1);
    const double w = mock.trueVelocityRadS(0);
    const double e = 0.5 * x.inertia * w * w;
    ASSERT_LT(e, energy_j) << "cycle " << k;
    energy_j = e;
    if (k == 250) {  // t = 0.5 s = 2 tau
      const double expected = 5.0 * std::exp(-0.5 * x.b_total / x.inertia);
      EXPECT_NEAR(w, expected, 1e-9 * expected);
    }
  }
  // After 1 s = 4 tau the energy is e^-8 of the start (w^2 decays at 2 / tau).
  EXPECT_NEAR(energy_j, std::exp(-8.0) * 0.5 * x.inertia * 25.0,
              1e-9 * std::exp(-8.0) * 0.5 * x.inertia * 25.0);
}

// A dead amplifier is an open circuit: no back-EMF braking, only b.
TEST(PlantPhysics, DeadActuatorDecaysWithViscousFrictionOnly) {
  RobotConfig config = freeConfig();
  config.actuators[0].plant.coulomb_nm = 0.0;
  const Analytic x = analyticOf(config.actuators[0]);
  MockOptions options;
  options.initial_velocity_rad_s[0] = 5.0;
  MockHardware mock(config, options);
  mock.start();
  mock.injectDeadActuator(0);
  (void)runCycles(mock, 3.0, 250);  // the output is ignored; t = 0.5 s = 1 tau_dead
  const double expected = 5.0 * std::exp(-0.5 * x.b_viscous / x.inertia);
  EXPECT_NEAR(mock.trueVelocityRadS(0), expected, 1e-9 * expected);
  EXPECT_EQ(mock.trueCurrentA(0), 0.0);
}

// With Coulomb friction the joint stops in finite time,
//   t_stop = tau ln(1 + b w0 / f_c),  x_stop = tau w0 - (f_c / b) t_stop,
// and stays stopped.
TEST(PlantPhysics, CoulombFrictionStopsJointInFiniteTimeAndHoldsIt) {
  const RobotConfig config = freeConfig();
  const Analytic x = analyticOf(config.actuators[0]);
  const double w0 = 5.0;
  const double tau_s = x.inertia / x.b_total;
  const double t_stop = tau_s * std::log(1.0 + x.b_total * w0 / x.coulomb);
  const double x_stop = tau_s * w0 - x.coulomb / x.b_total * t_stop;
  MockOptions options;
  options.initial_velocity_rad_s[0] = w0;
  MockHardware mock(config, options);
  mock.start();
  const auto before = static_cast<std::size_t>(t_stop / kPeriodS) - 2;
  (void)runCycles(mock, 0.0, before);
  EXPECT_GT(mock.trueVelocityRadS(0), 0.0);
  (void)runCycles(mock, 0.0, 4);
  EXPECT_EQ(mock.trueVelocityRadS(0), 0.0);
  const double stopped_at = mock.truePositionRad(0);
  std::printf("coulomb stop: t_stop %.4f s, x %.6f rad (analytic %.6f)\n", t_stop, stopped_at,
              x_stop);
  // The stop lands on a sub-step boundary: error below w h^2 / 2 ~ 1e-7 rad.
  EXPECT_NEAR(stopped_at, x_stop, 1e-6);
  (void)runCycles(mock, 0.0, 1000);
  EXPECT_EQ(mock.trueVelocityRadS(0), 0.0);
  EXPECT_EQ(mock.truePositionRad(0), stopped_at);
}

}  // namespace
}  // namespace skillsynth::hal::mock
