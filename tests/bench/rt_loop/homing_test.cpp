// Hard-stop homing on the bench plant (issue 20): the Gifu Hand description,
// the mock's hard stops and current model, the controller and the
// free-running executive. Each joint starts at a random angle with a random
// counter offset (an incremental counter powers up anywhere); homing must
// find every stop and leave each joint's angle within the encoder resolution
// plus the stop's compression under the homing current; a missing stop, a
// jammed joint and a fault during homing each end in FAULT naming the joint;
// enable is refused until every joint is referenced, and again after an
// outage.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "bench_rig.hpp"
#include "skillsynth/hal/conversions.hpp"

namespace skillsynth::rt::bench {
namespace {

constexpr double kMaxHomingS = 60.0;

/// The mock as the hand powers up: not referenced, each joint somewhere in
/// its range, each counter anywhere.
hal::mock::MockOptions unreferencedMock(const hal::RobotConfig& config, unsigned seed) {
  hal::mock::MockOptions options;
  options.referenced_at_start = false;
  std::mt19937 rng(seed);
  for (std::size_t i = 0; i < config.actuators.size(); ++i) {
    const hal::LimitsConfig& l = config.actuators[i].limits;
    std::uniform_real_distribution<double> angle(l.position_min_rad + 0.02,
                                                 l.position_max_rad - 0.02);
    std::uniform_int_distribution<std::int64_t> counts(-30000, 30000);
    options.initial_position_rad[i] = angle(rng);
    options.encoder_offset_counts[i] = counts(rng);
  }
  return options;
}

std::uint32_t allJoints(std::size_t n) {
  return n >= 32 ? ~std::uint32_t{0} : (std::uint32_t{1} << n) - 1U;
}

/// The refusal of the newest command in the status.
CommandRefusal lastRefusal(const StatusSnapshot& s) {
  return s.commands.total == 0 ? CommandRefusal::kNone
                               : s.commands.at(s.commands.total - 1).refusal;
}

/// Sends `home` and runs until the supervisor leaves HOMING (or the bound).
/// Returns the cycles it took.
std::uint64_t home(BenchRig& rig, std::uint32_t mask = 0) {
  rig.command(CommandKind::kHome, mask);
  rig.cycle();
  EXPECT_EQ(rig.last().state, SafetyState::kHoming);
  std::uint64_t cycles = 1;
  const auto limit = static_cast<std::uint64_t>(kMaxHomingS * 1e9) /
                     static_cast<std::uint64_t>(rig.config().period_ns);
  while (rig.last().state == SafetyState::kHoming && cycles < limit) {
    rig.cycle();
    ++cycles;
  }
  return cycles;
}

bool outputsSafe(BenchRig& rig) {
  for (std::size_t i = 0; i < rig.joints(); ++i) {
    if (rig.hardware().appliedOutput(i) != rig.hardware().safeOutput(i)) {
      return false;
    }
  }
  return true;
}

TEST(Homing, EnableIsRefusedUntilEveryJointIsReferenced) {
  const hal::RobotConfig config = gifuConfig();
  BenchRig rig(InterpolationMode::kHold, config, unreferencedMock(config, 1));
  rig.cycle();
  ASSERT_EQ(rig.last().state, SafetyState::kDisabled);
  EXPECT_EQ(rig.status().referenced_mask, 0U);
  rig.command(CommandKind::kEnable);
  rig.cycle();
  EXPECT_EQ(rig.last().state, SafetyState::kDisabled);
  EXPECT_EQ(lastRefusal(rig.status()), CommandRefusal::kNotReferenced);
  // Homing one finger is not enough.
  const std::uint32_t index_finger = 0b111U << 4;  // index_abd, index_prox, index_mid
  home(rig, index_finger);
  ASSERT_EQ(rig.last().state, SafetyState::kDisabled) << toString(rig.status().fault);
  EXPECT_EQ(rig.status().referenced_mask, index_finger);
  rig.command(CommandKind::kEnable);
  rig.cycle();
  EXPECT_EQ(lastRefusal(rig.status()), CommandRefusal::kNotReferenced);
  EXPECT_EQ(rig.last().state, SafetyState::kDisabled);
}

TEST(Homing, HardStopsReferenceEveryJointFromRandomOffsetsThenItTracks) {
  const hal::RobotConfig config = gifuConfig();
  for (const unsigned seed : {11U, 12U, 13U}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    BenchRig rig(InterpolationMode::kHold, config, unreferencedMock(config, seed));
    rig.cycle();
    ASSERT_EQ(rig.last().state, SafetyState::kDisabled);
    const std::uint64_t cycles = home(rig);
    ASSERT_EQ(rig.last().state, SafetyState::kDisabled)
        << toString(rig.status().fault) << " on joint " << rig.status().fault_joint;
    EXPECT_EQ(rig.status().referenced_mask, allJoints(rig.joints()));
    const double period_s = static_cast<double>(config.period_ns) * 1e-9;
    std::printf("seed %u: homing took %.2f s (%llu cycles)\n", seed,
                static_cast<double>(cycles) * period_s, static_cast<unsigned long long>(cycles));
    for (std::size_t i = 0; i < rig.joints(); ++i) {
      const hal::ActuatorConfig& a = config.actuators[i];
      const double resolution = std::abs(hal::EncoderDecoder(a.encoder).radPerCount());
      // The stop yields under the homing push: the plant's stop stiffness is
      // the full-output stall torque per penetration_at_stall_rad (1 mrad).
      const hal::mock::ActuatorPlantParams& p = rig.hardware().plantParams(i);
      const double push_nm = a.homing.current_limit_a * p.gear_ratio * p.torque_constant_nm_per_a;
      const double compression = push_nm / p.stop_stiffness_nm_per_rad;
      const double bound = resolution + compression + 1e-4;
      const double error = rig.last().position_rad[i] - rig.hardware().truePositionRad(i);
      const ActuatorHealth h = rig.controller().health(i);
      EXPECT_EQ(h.homing_phase, HomingPhase::kDone) << a.name;
      EXPECT_LT(std::abs(error), bound) << a.name;
      // At its home position: stop_angle - direction x backoff.
      const double home_rad = a.homing.stop_angle_rad - a.homing.direction * a.homing.backoff_rad;
      EXPECT_NEAR(rig.hardware().truePositionRad(i), home_rad, 0.01) << a.name;
      std::printf(
          "  %-12s done at %.2f s, angle error %+.4f mrad (bound %.4f mrad: 1 count "
          "%.4f + stop compression %.4f + 0.1)\n",
          a.name.c_str(), static_cast<double>(h.homing_done_cycle) * period_s, error * 1e3,
          bound * 1e3, resolution * 1e3, compression * 1e3);
    }
    // Now it may be enabled, and it tracks.
    hal::JointVector q{};
    for (std::size_t i = 0; i < rig.joints(); ++i) {
      q[i] = 0.2;
    }
    rig.enableAt(q, 2.0);
    for (std::size_t i = 0; i < rig.joints(); ++i) {
      EXPECT_NEAR(rig.hardware().truePositionRad(i), 0.2, 0.01) << config.actuators[i].name;
    }
  }
}

TEST(Homing, AMissingStopFaultsNamingTheJoint) {
  const hal::RobotConfig config = gifuConfig();
  BenchRig rig(InterpolationMode::kHold, config, unreferencedMock(config, 2));
  constexpr std::size_t kJoint = 5;  // index_prox
  rig.hardware().injectMissingStops(kJoint);
  rig.cycle();
  home(rig);
  EXPECT_EQ(rig.last().state, SafetyState::kFault);
  EXPECT_EQ(rig.status().fault, FaultCode::kHomingNoStop);
  EXPECT_EQ(rig.status().fault_joint, kJoint);
  EXPECT_EQ(rig.controller().health(kJoint).homing_phase, HomingPhase::kFailed);
  EXPECT_FALSE(rig.controller().health(kJoint).position_known);
  rig.cycle();
  EXPECT_TRUE(outputsSafe(rig));
}

TEST(Homing, AJammedJointFaultsNamingTheJoint) {
  const hal::RobotConfig config = gifuConfig();
  BenchRig rig(InterpolationMode::kHold, config, unreferencedMock(config, 3));
  constexpr std::size_t kJoint = 10;  // middle_mid
  rig.hardware().injectJam(kJoint);
  rig.cycle();
  home(rig);
  EXPECT_EQ(rig.last().state, SafetyState::kFault);
  EXPECT_EQ(rig.status().fault, FaultCode::kHomingJammed);
  EXPECT_EQ(rig.status().fault_joint, kJoint);
  EXPECT_FALSE(rig.controller().health(kJoint).position_known);
  // The joints homed before it (thumb and index fingers) are referenced.
  EXPECT_EQ(rig.status().referenced_mask & 0x7FU, 0x7FU);
  rig.cycle();
  EXPECT_TRUE(outputsSafe(rig));
}

TEST(Homing, AFaultDuringHomingAbortsToFaultNamingTheJoint) {
  const hal::RobotConfig config = gifuConfig();
  BenchRig rig(InterpolationMode::kHold, config, unreferencedMock(config, 4));
  constexpr std::size_t kJoint = 1;  // thumb_j2, in the first group
  rig.cycle();
  rig.command(CommandKind::kHome);
  for (int k = 0; k < 200; ++k) {  // 0.4 s: the thumb is moving
    rig.cycle();
  }
  ASSERT_EQ(rig.last().state, SafetyState::kHoming);
  rig.hardware().injectDeviceError(kJoint);
  rig.cycle();
  EXPECT_EQ(rig.last().state, SafetyState::kFault);
  EXPECT_EQ(rig.status().fault, FaultCode::kHalError);
  EXPECT_EQ(rig.status().fault_joint, kJoint);
  EXPECT_EQ(rig.controller().health(kJoint).homing_phase, HomingPhase::kFailed);
  EXPECT_EQ(rig.status().referenced_mask, 0U);
  rig.cycle();
  EXPECT_TRUE(outputsSafe(rig));
  // After reset the joints are still unreferenced: enable stays refused.
  rig.hardware().clearFaults();
  rig.command(CommandKind::kReset);
  rig.cycle();
  rig.command(CommandKind::kEnable);
  rig.cycle();
  EXPECT_EQ(lastRefusal(rig.status()), CommandRefusal::kNotReferenced);
}

TEST(Homing, DisableAbortsHomingAndTheJointsStayUnreferenced) {
  const hal::RobotConfig config = gifuConfig();
  BenchRig rig(InterpolationMode::kHold, config, unreferencedMock(config, 5));
  rig.cycle();
  rig.command(CommandKind::kHome);
  for (int k = 0; k < 100; ++k) {
    rig.cycle();
  }
  rig.command(CommandKind::kDisable);
  rig.cycle();
  EXPECT_EQ(rig.last().state, SafetyState::kDisabled);
  EXPECT_EQ(rig.status().referenced_mask, 0U);
  EXPECT_EQ(rig.controller().health(0).homing_phase, HomingPhase::kIdle);
  rig.cycle();
  EXPECT_TRUE(outputsSafe(rig));
}

TEST(Homing, HomeIsRefusedOutsideDisabled) {
  BenchRig rig;  // referenced at start
  hal::JointVector q{};
  rig.enableAt(q);
  rig.command(CommandKind::kHome);
  rig.cycle();
  EXPECT_EQ(rig.last().state, SafetyState::kEnabled);
  EXPECT_EQ(lastRefusal(rig.status()), CommandRefusal::kNotAllowedInState);
}

TEST(Homing, AnOutageAfterHomingRefusesEnableUntilHomedAgain) {
  const hal::RobotConfig config = gifuConfig();
  BenchRig rig(InterpolationMode::kHold, config, unreferencedMock(config, 6));
  rig.cycle();
  home(rig);
  ASSERT_EQ(rig.status().referenced_mask, allJoints(rig.joints()));
  // An outage longer than the unwrap can bridge: FAULT lost_frames, then the
  // angle is unknown.
  constexpr std::size_t kJoint = 8;  // middle_prox
  rig.hardware().injectLostFrames(kJoint, 400);
  for (int k = 0; k < 410; ++k) {
    rig.cycle();
  }
  EXPECT_EQ(rig.last().state, SafetyState::kFault);
  EXPECT_FALSE(rig.controller().health(kJoint).position_known);
  rig.command(CommandKind::kReset);
  rig.cycle();
  ASSERT_EQ(rig.last().state, SafetyState::kDisabled);
  rig.command(CommandKind::kEnable);
  rig.cycle();
  EXPECT_EQ(lastRefusal(rig.status()), CommandRefusal::kPositionUnknown);
  // A reset does not re-reference a joint that has a homing method ...
  rig.command(CommandKind::kReset);
  rig.cycle();
  EXPECT_FALSE(rig.controller().health(kJoint).position_known);
  // ... homing it does.
  home(rig, std::uint32_t{1} << kJoint);
  ASSERT_EQ(rig.last().state, SafetyState::kDisabled) << toString(rig.status().fault);
  EXPECT_EQ(rig.status().referenced_mask, allJoints(rig.joints()));
  hal::JointVector q{};
  rig.enableAt(q);
}

}  // namespace
}  // namespace skillsynth::rt::bench
