// The fault matrix (issue 8, docs/safety.md): every fault the controller
// promises to handle, injected into a running loop on the bench mock (Gifu
// Hand description, free-running executive), with the state it must reach,
// the bound in cycles the configuration implies, the reaction measured in
// cycles from the injection, and the outputs from then on: at the backend's
// safe value in FAULT/ESTOP and after the loop ends, holding in HOLD, tracking
// in ENABLED. The test prints the table docs/safety.md carries.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "bench_rig.hpp"
#include "skillsynth/rt/setpoint_validator.hpp"

namespace skillsynth::rt::bench {
namespace {

constexpr std::size_t kJoint = 6;  // index_mid

enum class After : std::uint8_t { kSafe, kHold, kTracking };

const char* toString(After a) {
  switch (a) {
    case After::kSafe:
      return "safe";
    case After::kHold:
      return "hold";
    case After::kTracking:
      return "tracking";
  }
  return "?";
}

// What the stream does during a row.
enum class Stream : std::uint8_t {
  kLive,        // fresh setpoints at 30 Hz, validated as the comms thread does
  kSilent,      // nothing arrives (host killed)
  kRepeated,    // the host repeats its last sample (same sequence): stale
  kNotFinite,   // every sample has a NaN position
  kOutOfLimit,  // every sample is beyond the position limit
};

struct Row {
  std::string fault;
  std::function<void(BenchRig&)> inject;  // before the first measured cycle
  std::function<void(BenchRig&)> each;    // before every measured cycle (or empty)
  Stream stream = Stream::kLive;
  double target_rad = 0.1;  // the stream's position for kJoint after the injection
  SafetyState expected_state = SafetyState::kFault;
  FaultCode expected_fault = FaultCode::kNone;
  After after = After::kSafe;
  std::function<int(const hal::RobotConfig&)> bound;  // cycles
  std::string bound_rule;
  // Homing row: the rig starts unreferenced in DISABLED (no stream), `inject`
  // sends `home` (after its fault, or followed by it), and the fault must
  // name kHomingJoint.
  bool homing = false;
};

constexpr std::size_t kHomingJoint = 0;  // thumb_j1: the first group of the homing sequence

struct Result {
  int measured = -1;  // cycles from the injection to the expected state, 1 = the next cycle
  bool after_ok = false;
  std::string note;
};

int cyclesOf(double seconds, const hal::RobotConfig& c) {
  return static_cast<int>(std::ceil(seconds * 1e9 / static_cast<double>(c.period_ns) - 1e-9));
}

bool outputsSafe(BenchRig& rig) {
  for (std::size_t i = 0; i < rig.joints(); ++i) {
    if (rig.executive().lastOutputs().output[i] != rig.hardware().safeOutput(i) ||
        rig.hardware().appliedOutput(i) != rig.hardware().safeOutput(i)) {
      return false;
    }
  }
  return true;
}

// Sends one sample per 30 Hz slot according to `stream`, validated against
// the robot's limits and the last accepted sequence as the comms thread does.
class Streamer {
 public:
  explicit Streamer(const hal::RobotConfig& config)
      : limits_(setpointLimitsFrom(config)), period_ns_(config.period_ns) {
    sample_.joint_count = static_cast<std::uint32_t>(config.actuators.size());
    for (std::uint32_t i = 0; i < sample_.joint_count; ++i) {
      sample_.position_rad[i] = 0.1;
    }
  }
  void setTarget(double q) { sample_.position_rad[kJoint] = q; }

  void tick(BenchRig& rig, Stream stream) {
    const std::int64_t now = rig.nextCycleNs();
    if (now < next_send_ns_) {
      return;
    }
    next_send_ns_ = now + 33'333'333;
    if (stream == Stream::kSilent) {
      return;
    }
    Setpoint s = sample_;
    if (stream != Stream::kRepeated || last_accepted_ == 0) {
      s.sequence = ++sequence_;
      s.stamp_ns = now;
    } else {
      s.sequence = last_accepted_;
      s.stamp_ns = last_stamp_;
    }
    if (stream == Stream::kNotFinite) {
      s.position_rad[kJoint] = std::nan("");
    }
    if (stream == Stream::kOutOfLimit) {
      s.position_rad[kJoint] = limits_.position_max_rad[kJoint] + 0.5;
    }
    if (validateSetpoint(s, limits_, last_accepted_) != SetpointVerdict::kOk) {
      ++rejected_;
      return;
    }
    last_accepted_ = s.sequence;
    last_stamp_ = s.stamp_ns;
    rig.offer(s);
  }
  [[nodiscard]] std::uint64_t rejected() const { return rejected_; }

 private:
  SetpointLimits limits_;
  std::int64_t period_ns_;
  Setpoint sample_{};
  std::uint64_t sequence_ = 0;
  std::uint64_t last_accepted_ = 0;
  std::int64_t last_stamp_ = 0;
  std::int64_t next_send_ns_ = 0;
  std::uint64_t rejected_ = 0;
};

hal::mock::MockOptions unreferencedMock() {
  hal::mock::MockOptions options;
  for (std::size_t i = 0; i < hal::kMaxJoints; ++i) {
    options.initial_position_rad[i] = 0.1;
    options.encoder_offset_counts[i] = 1234 * static_cast<std::int64_t>(i) - 9000;
  }
  return options;
}

Result runRow(const Row& row) {
  // The stall and overrun rows inject real late cycles, which count only when
  // compute time is charged; every other row runs on simulated time alone.
  const bool timing_row =
      row.expected_fault == FaultCode::kStall || row.expected_fault == FaultCode::kOverruns;
  BenchRig rig(InterpolationMode::kHold, gifuConfig(),
               row.homing ? unreferencedMock() : referencedMock(), timing_row);
  Streamer streamer(rig.config());
  Result r;
  rig.cycle();
  if (!row.homing) {
    // Enabled and settled on the stream first.
    rig.command(CommandKind::kEnable);
    for (int k = 0; k < 750; ++k) {
      streamer.tick(rig, Stream::kLive);
      rig.cycle();
    }
    if (rig.last().state != SafetyState::kEnabled) {
      r.note = "not ENABLED before the injection";
      return r;
    }
  }
  const Stream stream = row.homing ? Stream::kSilent : row.stream;
  streamer.setTarget(row.target_rad);
  const std::uint64_t limited_before = rig.status().reference_limited_cycles;
  if (row.inject) {
    row.inject(rig);
  }
  const int horizon = row.bound(rig.config()) + 200;
  double max_ref_speed = 0.0;
  double prev_ref = rig.last().reference_rad[kJoint];
  for (int k = 1; k <= horizon; ++k) {
    if (row.each) {
      row.each(rig);
    }
    streamer.tick(rig, stream);
    const StateSample& s = rig.cycle();
    max_ref_speed = std::max(max_ref_speed, std::abs(s.reference_rad[kJoint] - prev_ref));
    prev_ref = s.reference_rad[kJoint];
    const bool reached =
        row.expected_state == SafetyState::kEnabled
            ? rig.status().reference_limited_cycles > limited_before || row.target_rad == 0.1
            : s.state == row.expected_state;
    if (r.measured < 0 && reached) {
      r.measured = k;
    }
  }
  // From then on: 100 more cycles, then the loop ends (final safe cycle).
  bool after_ok = r.measured >= 0;
  for (int k = 0; k < 100; ++k) {
    if (row.each) {
      row.each(rig);
    }
    streamer.tick(rig, stream);
    const StateSample& s = rig.cycle();
    if (s.state != row.expected_state) {
      after_ok = false;
      r.note = std::string("left ") + std::string(rt::toString(row.expected_state)) + ": " +
               std::string(rt::toString(rig.status().fault));
    }
    switch (row.after) {
      case After::kSafe:
        after_ok = after_ok && outputsSafe(rig);
        break;
      case After::kHold:
        after_ok = after_ok && std::abs(s.reference_rad[kJoint] - s.position_rad[kJoint]) < 0.05;
        break;
      case After::kTracking:
        after_ok = after_ok && max_ref_speed <=
                                   rig.config().actuators[kJoint].limits.velocity_max_rad_s * 1e-9 *
                                       static_cast<double>(rig.config().period_ns) * (1.0 + 1e-9);
        break;
    }
  }
  if (row.expected_state == SafetyState::kFault || row.expected_state == SafetyState::kEstop) {
    if (rig.status().fault != row.expected_fault) {
      after_ok = false;
      r.note = std::string("fault ") + std::string(rt::toString(rig.status().fault));
    }
    if (row.homing && rig.status().fault_joint != kHomingJoint) {
      after_ok = false;
      r.note = "fault names joint " + std::to_string(rig.status().fault_joint);
    }
  }
  if (row.homing && row.expected_state == SafetyState::kDisabled) {
    const CommandOutcomeLog& log = rig.status().commands;
    const CommandRefusal refusal =
        log.total == 0 ? CommandRefusal::kNone : log.at(log.total - 1).refusal;
    if (refusal != CommandRefusal::kNotReferenced) {
      after_ok = false;
      r.note = "enable not refused as not_referenced";
    } else {
      r.note = "refused: not_referenced";
    }
  }
  rig.finish();
  after_ok = after_ok && outputsSafe(rig);  // whatever the state, the loop ends safe
  r.after_ok = after_ok;
  if (row.stream == Stream::kNotFinite || row.stream == Stream::kOutOfLimit) {
    r.note = std::to_string(streamer.rejected()) + " samples rejected, none applied";
  }
  return r;
}

std::vector<Row> matrix() {
  const auto timeout = [](const hal::RobotConfig& c) {
    return cyclesOf(c.safety.setpoint_timeout_s, c) + 1;
  };
  const auto one = [](const hal::RobotConfig&) { return 1; };
  std::vector<Row> rows;
  rows.push_back({"stale setpoint (repeated sample)",
                  {},
                  {},
                  Stream::kRepeated,
                  0.1,
                  SafetyState::kHold,
                  FaultCode::kNone,
                  After::kHold,
                  timeout,
                  "setpoint_timeout_s / T + 1"});
  rows.push_back({"NaN/inf setpoint",
                  {},
                  {},
                  Stream::kNotFinite,
                  0.1,
                  SafetyState::kHold,
                  FaultCode::kNone,
                  After::kHold,
                  timeout,
                  "rejected before the loop; then setpoint_timeout_s / T + 1"});
  rows.push_back({"out-of-limit setpoint",
                  {},
                  {},
                  Stream::kOutOfLimit,
                  0.1,
                  SafetyState::kHold,
                  FaultCode::kNone,
                  After::kHold,
                  timeout,
                  "rejected before the loop; then setpoint_timeout_s / T + 1"});
  rows.push_back({"too-fast reference (0.03 rad step in one sample)",
                  {},
                  {},
                  Stream::kLive,
                  0.13,
                  SafetyState::kEnabled,
                  FaultCode::kNone,
                  After::kTracking,
                  [](const hal::RobotConfig& c) { return cyclesOf(1.0 / 30.0, c) + 1; },
                  "limited in the cycle the sample applies (it arrives within one 30 Hz "
                  "interval: 1/30 s / T + 1)"});
  // A second publisher never reaches the loop: the comms thread's ingress
  // gate drops its samples (a DDS property, tested between real processes by
  // StreamOwnerTest.SecondPublisherIsRejectedAndCountedPerWriter; its row in
  // docs/safety.md is written by hand, like SIGTERM's).
  rows.push_back({"encoder jump",
                  [](BenchRig& rig) {
                    const hal::EncoderConfig& enc = rig.config().actuators[kJoint].encoder;
                    const double rad_per_count =
                        2.0 * std::numbers::pi / (enc.counts_per_rev * enc.gear_ratio);
                    rig.hardware().injectEncoderJump(
                        kJoint, static_cast<std::int64_t>(std::ceil(
                                    2.0 * rig.config().safety.encoder_jump_rad / rad_per_count)));
                  },
                  {},
                  Stream::kLive,
                  0.1,
                  SafetyState::kFault,
                  FaultCode::kEncoderJump,
                  After::kSafe,
                  one,
                  "1 (the cycle of the jump)"});
  rows.push_back(
      {"encoder stuck while driven",
       [](BenchRig& rig) { rig.hardware().injectStuckEncoder(kJoint); },
       {},
       Stream::kLive,
       0.5,
       SafetyState::kFault,
       FaultCode::kEncoderStuck,
       After::kSafe,
       [](const hal::RobotConfig& c) { return cyclesOf(c.safety.stuck_encoder_time_s, c) + 60; },
       "stuck_encoder_time_s / T + 60 (the limited reference needs up to 60 "
       "cycles to command more than stuck_encoder_current_a)"});
  rows.push_back({"ADC saturation",
                  [](BenchRig& rig) { rig.hardware().injectAdcSaturation(kJoint); },
                  {},
                  Stream::kLive,
                  0.1,
                  SafetyState::kFault,
                  FaultCode::kAdcSaturation,
                  After::kSafe,
                  one,
                  "1"});
  rows.push_back({"overcurrent (0.85 A measured)",
                  [](BenchRig& rig) { rig.hardware().injectCurrentOffset(kJoint, 0.85); },
                  {},
                  Stream::kLive,
                  0.1,
                  SafetyState::kFault,
                  FaultCode::kCurrentLimit,
                  After::kSafe,
                  [](const hal::RobotConfig& c) {
                    const double fault_a = hal::currentFaultA(c.actuators[kJoint].limits);
                    return static_cast<int>(std::ceil(c.safety.current_filter_s /
                                                      (static_cast<double>(c.period_ns) * 1e-9) *
                                                      std::log(0.85 / (0.85 - fault_a)))) +
                           1;
                  },
                  "ceil(current_filter_s / T ln(I / (I - current_fault_a))) + 1"});
  rows.push_back({"I2t (0.6 A measured)",
                  [](BenchRig& rig) { rig.hardware().injectCurrentOffset(kJoint, 0.6); },
                  {},
                  Stream::kLive,
                  0.1,
                  SafetyState::kFault,
                  FaultCode::kI2t,
                  After::kSafe,
                  [](const hal::RobotConfig& c) {
                    const hal::LimitsConfig& l = c.actuators[kJoint].limits;
                    const double cont = hal::i2tContinuousA(l);
                    const double budget =
                        (l.current_max_a * l.current_max_a - cont * cont) * l.i2t_peak_time_s;
                    return cyclesOf(budget / (0.6 * 0.6 - cont * cont), c) + 10;
                  },
                  "(current_max_a^2 - i2t_continuous_a^2) i2t_peak_time_s / (I^2 - "
                  "i2t_continuous_a^2) / T + 10 (filter lag)"});
  rows.push_back(
      {"HAL read error",
       [](BenchRig& rig) { rig.hardware().injectReadError(hal::HalStatus::kDeviceError, 1); },
       {},
       Stream::kLive,
       0.1,
       SafetyState::kFault,
       FaultCode::kHalError,
       After::kSafe,
       one,
       "1"});
  rows.push_back({"HAL write error",
                  [](BenchRig& rig) { rig.hardware().injectWriteError(1); },
                  {},
                  Stream::kLive,
                  0.1,
                  SafetyState::kFault,
                  FaultCode::kHalError,
                  After::kSafe,
                  [](const hal::RobotConfig&) { return 2; },
                  "2 (the failed write is known after it returns)"});
  rows.push_back({"lost frames below the tolerance",
                  [](BenchRig& rig) {
                    rig.hardware().injectLostFrames(kJoint,
                                                    rig.config().safety.lost_frame_tolerance);
                  },
                  {},
                  Stream::kLive,
                  0.1,
                  SafetyState::kEnabled,
                  FaultCode::kNone,
                  After::kTracking,
                  one,
                  "ridden through: stays ENABLED"});
  rows.push_back({"lost frames above the tolerance",
                  [](BenchRig& rig) { rig.hardware().injectLostFrames(kJoint, 1000); },
                  {},
                  Stream::kLive,
                  0.1,
                  SafetyState::kFault,
                  FaultCode::kLostFrames,
                  After::kSafe,
                  [](const hal::RobotConfig& c) {
                    return static_cast<int>(c.safety.lost_frame_tolerance) + 1;
                  },
                  "lost_frame_tolerance + 1"});
  rows.push_back({"one long stall (2 x stall_fault_s)",
                  [](BenchRig& rig) {
                    rig.hardware().injectLateCycle(
                        static_cast<std::int64_t>(2.0 * rig.config().safety.stall_fault_s * 1e9));
                  },
                  {},
                  Stream::kLive,
                  0.1,
                  SafetyState::kFault,
                  FaultCode::kStall,
                  After::kSafe,
                  [](const hal::RobotConfig&) { return 2; },
                  "2 (the stalled cycle, then the next one starts late)"});
  rows.push_back(
      {"repeated overruns (1.5 T each)",
       {},
       [](BenchRig& rig) { rig.hardware().injectLateCycle(3 * rig.config().period_ns / 2); },
       Stream::kLive,
       0.1,
       SafetyState::kFault,
       FaultCode::kOverruns,
       After::kSafe,
       [](const hal::RobotConfig& c) { return static_cast<int>(c.safety.overrun_fault_limit) + 2; },
       "overrun_fault_limit + 2"});
  rows.push_back({"host killed (stream stops)",
                  {},
                  {},
                  Stream::kSilent,
                  0.1,
                  SafetyState::kHold,
                  FaultCode::kNone,
                  After::kHold,
                  timeout,
                  "setpoint_timeout_s / T + 1"});
  rows.push_back({"estop",
                  [](BenchRig& rig) { rig.command(CommandKind::kEstop); },
                  {},
                  Stream::kLive,
                  0.1,
                  SafetyState::kEstop,
                  FaultCode::kEstopCommand,
                  After::kSafe,
                  one,
                  "1 (the cycle the command arrives)"});
  // Homing (issue 20): from DISABLED, unreferenced, the stream silent.
  const auto homing_row = [](std::string fault, std::function<void(BenchRig&)> inject,
                             SafetyState state, FaultCode code,
                             std::function<int(const hal::RobotConfig&)> bound, std::string rule) {
    Row row{
        std::move(fault), std::move(inject), {}, Stream::kSilent, 0.1, state, code, After::kSafe,
        std::move(bound), std::move(rule)};
    row.homing = true;
    return row;
  };
  rows.push_back(homing_row(
      "enable while a joint is unreferenced",
      [](BenchRig& rig) { rig.command(CommandKind::kEnable); }, SafetyState::kDisabled,
      FaultCode::kNone, one, "1 (refused in the cycle it arrives; outputs stay safe)"));
  rows.push_back(homing_row(
      "homing: no stop within max_travel_rad",
      [](BenchRig& rig) {
        rig.hardware().injectMissingStops(kHomingJoint);
        rig.command(CommandKind::kHome);
      },
      SafetyState::kFault, FaultCode::kHomingNoStop,
      [](const hal::RobotConfig& c) {
        const hal::HomingConfig& h = c.actuators[kHomingJoint].homing;
        return cyclesOf((h.clearance_rad + h.max_travel_rad) / h.speed_rad_s + 0.1, c) + 50;
      },
      "(clearance_rad + max_travel_rad) / speed_rad_s / T + 0.1 s / T (clearance settle) + 50 "
      "(acceleration, filter lag); counted from `home`"));
  rows.push_back(homing_row(
      "homing: jammed joint (stop found too early)",
      [](BenchRig& rig) {
        rig.hardware().injectJam(kHomingJoint);
        rig.command(CommandKind::kHome);
      },
      SafetyState::kFault, FaultCode::kHomingJammed,
      [](const hal::RobotConfig& c) {
        const hal::ActuatorConfig& a = c.actuators[kHomingJoint];
        const double rise_s =
            a.homing.stop_current_a / (a.gains.kp_a_per_rad * a.homing.speed_rad_s);
        return 2 * cyclesOf(a.homing.stop_time_s + rise_s, c) + 2;
      },
      "2 x (stop_time_s + stop_current_a / (kp speed_rad_s)) / T + 2 (blocked in the clearance "
      "move, then at once in the search); counted from `home`"));
  rows.push_back(homing_row(
      "homing: HAL error of the joint being homed",
      [](BenchRig& rig) {
        rig.command(CommandKind::kHome);
        for (int k = 0; k < 150; ++k) {
          rig.cycle();
        }
        rig.hardware().injectDeviceError(kHomingJoint);
      },
      SafetyState::kFault, FaultCode::kHalError, one,
      "1 (injected 0.3 s into the homing, while the joint moves)"));
  return rows;
}

TEST(FaultMatrix, EveryFaultReachesItsStateWithinItsBoundAndStaysSafe) {
  const std::vector<Row> rows = matrix();
  std::printf(
      "\n| fault | expected | bound (cycles) | measured (cycles) | outputs after | bound rule |\n");
  std::printf("| --- | --- | --- | --- | --- | --- |\n");
  for (const Row& row : rows) {
    std::string expected(rt::toString(row.expected_state));
    if (row.expected_fault != FaultCode::kNone) {
      expected += " (" + std::string(rt::toString(row.expected_fault)) + ")";
    }
    const Result r = runRow(row);
    const int bound = row.bound(BenchRig{}.config());
    std::printf("| %s | %s | %d | %d | %s%s | %s%s%s |\n", row.fault.c_str(), expected.c_str(),
                bound, r.measured, toString(row.after), r.after_ok ? "" : " (FAILED)",
                row.bound_rule.c_str(), r.note.empty() ? "" : "; ", r.note.c_str());
    EXPECT_GE(r.measured, 1) << row.fault << ": never reached " << expected << " " << r.note;
    EXPECT_LE(r.measured, bound) << row.fault;
    EXPECT_TRUE(r.after_ok) << row.fault << ": outputs after " << r.note;
  }
  std::fflush(stdout);
}

}  // namespace
}  // namespace skillsynth::rt::bench
