// Each fault the mock can inject reaches FAULT with the matching code, and
// the outputs are zero in the very cycle the supervisor enters FAULT.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "bench_rig.hpp"

namespace skillsynth::rt::bench {
namespace {

enum class Injected { kStuckEncoder, kEncoderJump, kAdcSaturation, kDeadActuator, kLateCycles };

struct FaultCase {
  Injected injected;
  FaultCode expected;
  const char* name;
  bool needs_motion;  // the fault only shows while the joint is commanded
  int within_cycles;  // FAULT this many cycles after the injection at most (-1: computed)
};

class BenchFault : public ::testing::TestWithParam<FaultCase> {};

constexpr std::size_t kJoint = 6;  // index_mid: the coupled one, for good measure

TEST_P(BenchFault, ReachesFaultWithZeroOutputInTheSameCycle) {
  const FaultCase& c = GetParam();
  // Late cycles are real busy waits: they count only with compute time charged.
  BenchRig rig(InterpolationMode::kHold, gifuConfig(), referencedMock(),
               c.injected == Injected::kLateCycles);
  hal::JointVector q{};
  for (std::size_t i = 0; i < rig.joints(); ++i) {
    q[i] = 0.1;
  }
  rig.enableAt(q);
  hal::mock::MockHardware& hw = rig.hardware();
  const hal::EncoderConfig& enc = rig.config().actuators[kJoint].encoder;
  const double rad_per_count = 2.0 * std::numbers::pi / (enc.counts_per_rev * enc.gear_ratio);
  switch (c.injected) {
    case Injected::kStuckEncoder:
      hw.injectStuckEncoder(kJoint);
      break;
    case Injected::kEncoderJump: {
      const double jump = 2.0 * rig.config().safety.encoder_jump_rad;
      hw.injectEncoderJump(kJoint, static_cast<std::int64_t>(std::ceil(jump / rad_per_count)));
      break;
    }
    case Injected::kAdcSaturation:
      hw.injectAdcSaturation(kJoint);
      break;
    case Injected::kDeadActuator:
      hw.injectDeadActuator(kJoint);
      break;
    case Injected::kLateCycles:
      break;  // injected per cycle below
  }
  if (c.needs_motion) {
    q[kJoint] = 0.4;  // kp * 0.3 rad = 0.48 A, above the stuck threshold (0.25 A)
  }
  const std::int64_t late_ns = 3 * rig.config().period_ns / 2;  // each cycle 1.5 periods long

  int cycles = 0;
  bool faulted = false;
  rig.stream(
      2.0, [&](double, hal::JointVector& p, hal::JointVector&) { p = q; },
      [&](const StateSample& s) {
        if (faulted) {
          return;
        }
        ++cycles;
        if (c.injected == Injected::kLateCycles) {
          hw.injectLateCycle(late_ns);  // the next cycle's read runs late
        }
        if (s.state != SafetyState::kFault) {
          return;
        }
        faulted = true;
        // Late cycles: the read of cycle 2 is the first late one, cycle 3 the
        // first the executive flags, and the controller faults once more than
        // overrun_fault_limit consecutive cycles were flagged: cycle limit + 3.
        const int within = c.within_cycles >= 0
                               ? c.within_cycles
                               : static_cast<int>(rig.config().safety.overrun_fault_limit) + 3;
        EXPECT_LE(cycles, within);
        if (c.injected == Injected::kLateCycles) {
          EXPECT_EQ(cycles, within) << "FAULT before the overrun limit was passed";
        }
        for (std::size_t i = 0; i < rig.joints(); ++i) {
          EXPECT_EQ(s.command_a[i], 0.0) << "command " << i << " in the FAULT cycle";
          EXPECT_EQ(rig.executive().lastOutputs().output[i], 0.0)
              << "output " << i << " in the FAULT cycle";
        }
      });
  ASSERT_TRUE(faulted) << c.name << ": no FAULT within 2 s; state " << toString(rig.status().state);
  EXPECT_EQ(rig.status().fault, c.expected) << c.name << ": got " << toString(rig.status().fault);
  if (c.injected != Injected::kLateCycles) {
    EXPECT_EQ(rig.status().fault_joint, kJoint);
  } else {
    EXPECT_GE(rig.executive().stats().overruns, rig.config().safety.overrun_fault_limit + 1);
  }
  // Latched: still FAULT and still zero after more cycles with a live stream.
  hw.clearFaults();
  rig.stream(0.2, [&](double, hal::JointVector& p, hal::JointVector&) { p = q; });
  EXPECT_EQ(rig.last().state, SafetyState::kFault);
  for (std::size_t i = 0; i < rig.joints(); ++i) {
    EXPECT_EQ(rig.executive().lastOutputs().output[i], 0.0);
  }
}

// Stuck and dead: the stuck timer (0.2 s = 100 cycles) runs from the first
// cycle the command exceeds the threshold, after the rate-limited reference
// has moved far enough from the frozen measurement (up to 60 cycles).
INSTANTIATE_TEST_SUITE_P(
    Faults, BenchFault,
    ::testing::Values(
        FaultCase{Injected::kStuckEncoder, FaultCode::kEncoderStuck, "stuck_encoder", true, 160},
        FaultCase{Injected::kEncoderJump, FaultCode::kEncoderJump, "encoder_jump", false, 1},
        FaultCase{Injected::kAdcSaturation, FaultCode::kAdcSaturation, "adc_saturation", false, 1},
        FaultCase{Injected::kDeadActuator, FaultCode::kEncoderStuck, "dead_actuator", true, 160},
        FaultCase{Injected::kLateCycles, FaultCode::kOverruns, "late_cycles", false, -1}),
    [](const ::testing::TestParamInfo<FaultCase>& param_info) {
      return std::string(param_info.param.name);
    });

}  // namespace
}  // namespace skillsynth::rt::bench
