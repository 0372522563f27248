#pragma once
// What crosses between the RT thread and the non-RT comms thread, and the
// lock-free channels that carry it. The comms thread (DDS) is the only other
// party; the RT thread never sees a DDS type.

#include <atomic>
#include <cstdint>

#include "skillsynth/hal/joint_types.hpp"
#include "skillsynth/rt/command_result.hpp"
#include "skillsynth/rt/safety_state.hpp"
#include "skillsynth/rt/spsc_ring.hpp"
#include "skillsynth/rt/triple_buffer.hpp"

namespace skillsynth::rt {

enum class SetpointMode : std::uint8_t {
  kPosition = 0,  ///< track position (+ velocity, feed-forward)
  kHold = 1,      ///< hold the measured position (operator hold from the stream)
};

/// One validated setpoint, per actuator. `stamp_ns` is the source's
/// CLOCK_MONOTONIC time; only differences between stamps are used by the RT
/// side, so the host's clock need not be synchronised.
struct Setpoint {
  std::uint64_t sequence = 0;
  std::int64_t stamp_ns = 0;
  SetpointMode mode = SetpointMode::kPosition;
  std::uint32_t joint_count = 0;
  hal::JointVector position_rad{};
  hal::JointVector velocity_rad_s{};
  hal::JointVector feedforward_a{};
};

/// Operator commands, comms -> RT.
enum class CommandKind : std::uint8_t {
  kEnable = 0,
  kDisable = 1,
  kHold = 2,
  kEstop = 3,
  kReset = 4,
  kHome = 5,  ///< DISABLED -> HOMING for the joints of joint_mask
};
/// The highest CommandKind (what a wire value is checked against).
inline constexpr CommandKind kLastCommandKind = CommandKind::kHome;

struct Command {
  CommandKind kind = CommandKind::kDisable;
  std::uint64_t sequence = 0;
  /// kHome: bit i = actuator i; 0 = every joint with a homing method.
  std::uint32_t joint_mask = 0;
};

/// One cycle's state, RT -> comms (decimated by the comms thread).
struct StateSample {
  std::uint64_t cycle = 0;
  /// The cycle's control time (Controller::cycle's now_ns): CLOCK_MONOTONIC
  /// at wake-up, or the cycle's deadline with ControlTime::kDeadline (the
  /// bench mock), or simulated time in free run. Not the sensors' own stamp.
  std::int64_t stamp_ns = 0;
  std::uint32_t joint_count = 0;
  SafetyState state = SafetyState::kInit;
  hal::JointVector position_rad{};
  hal::JointVector velocity_rad_s{};
  hal::JointVector current_a{};          ///< measured motor current
  hal::JointVector command_a{};          ///< commanded current (after saturation)
  hal::JointVector reference_rad{};      ///< interpolated reference in force
  hal::JointVector setpoint_rad{};       ///< what the stream asked, before the reference limiter
  std::uint64_t setpoint_sequence = 0;   ///< sequence of the setpoint in force
  std::int64_t setpoint_stamp_ns = 0;    ///< its source stamp
  std::int64_t setpoint_applied_ns = 0;  ///< CLOCK_MONOTONIC when the RT side first applied it
};

/// Latency summary, microseconds.
struct LatencySummary {
  double p50_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
};

/// Latest status, RT -> comms.
struct StatusSnapshot {
  std::uint64_t cycles = 0;
  SafetyState state = SafetyState::kInit;
  FaultCode fault = FaultCode::kNone;
  std::uint32_t fault_joint = 0;  ///< actuator index the fault concerns
  std::uint64_t overruns = 0;
  std::uint64_t last_command_sequence = 0;  ///< acknowledgement of commands
  CommandOutcomeLog commands;               ///< what became of each command applied
  /// Accepted enables so far: the comms thread opens the setpoint stream to a
  /// new owner when it changes (the owner changes only through enable).
  std::uint64_t enable_epoch = 0;
  std::int64_t setpoint_age_ns = -1;           ///< -1: no stream yet
  std::uint64_t setpoints_applied = 0;         ///< setpoints taken while ENABLED
  std::uint64_t setpoints_refused = 0;         ///< refused by the RT side (stamp not plausible)
  std::uint64_t reference_limited_cycles = 0;  ///< cycles the velocity/acceleration limits bound
  std::uint64_t state_samples_dropped = 0;     ///< the state ring was full
  /// Bit i: actuator i's angle is referenced (homed, or trusted at start).
  /// Enable is refused unless every actuator's bit is set.
  std::uint32_t referenced_mask = 0;
  std::uint32_t homing_mask = 0;               ///< the joints of the current (or last) homing
  hal::PerJoint<std::uint8_t> homing_phase{};  ///< rt::HomingPhase per actuator
  hal::JointVector reference_offset_rad{};     ///< added to each decoded angle by referencing
  LatencySummary wakeup;
  LatencySummary compute;
};

/// The channels between one RT loop and its comms thread. Each has exactly one
/// writer thread and one reader thread, named in the member's comment.
struct ControllerChannels {
  TripleBuffer<Setpoint> setpoints;     ///< comms writes, RT reads
  SpscRing<Command, 16> commands;       ///< comms pushes, RT pops
  SpscRing<StateSample, 1024> states;   ///< RT pushes, comms pops
  TripleBuffer<StatusSnapshot> status;  ///< RT writes, comms reads
};

}  // namespace skillsynth::rt
