#pragma once
// Hard-stop homing of the joints of one robot, on the RT thread: the
// reference each joint in homing follows, one group of joints after the
// other (robot description `homing_sequence`), and the moment each one is
// referenced. The controller feeds every reference it produces through the
// same reference limiter, PD (clamped to homing.current_limit_a) and fault
// checks as normal motion; this class only decides where to go.
//
// Per joint (homing.* of the robot description, d = direction):
//   clearance  move -d x clearance_rad away from the stop at speed_rad_s, so a
//              joint that rests on its stop does not start the search on it;
//              blocked (the other stop) is fine: the search starts there
//   search     move +d at speed_rad_s, the reference at most `lead` ahead of
//              the joint; the stop is |current| >= stop_current_a and
//              |velocity| <= stop_velocity_rad_s for stop_time_s
//                no stop within max_travel_rad of the search start => kHomingNoStop
//                the stop within min_travel_rad                   => kHomingJammed
//   found      the offset that makes the joint read stop_angle_rad now
//              (reported once in Step::shift_rad: the controller adds it to
//              its decoded angle, and so do the references here)
//   backoff    move to stop_angle_rad - d x backoff_rad and settle: referenced
// Each move also has a time bound, 1.5 x its distance at speed_rad_s plus
// 0.6 s, for a joint that neither moves nor shows a current (no current
// sensor, a dead amplifier): a clearance past it starts the search there, a
// search past it is kHomingNoStop, a back-off past it kHomingJammed.
// An absolute joint (homing.method absolute) does not move: its angle (the
// decoded one plus its stored offset) must lie within the position limits
// widened by plausibility_rad, then it is referenced, else
// kHomingOffsetImplausible.
// Joints of later groups, and those done, hold where they are.
// Fixed memory, noexcept after construction.

#include <cstdint>

#include "skillsynth/hal/joint_types.hpp"
#include "skillsynth/hal/robot_config.hpp"
#include "skillsynth/rt/joint_reference.hpp"
#include "skillsynth/rt/safety_state.hpp"

namespace skillsynth::rt {

/// Where one joint is in homing. The numbers are on the wire
/// (ControllerStatus.homing_phase): append, never renumber.
enum class HomingPhase : std::uint8_t {
  kIdle = 0,       ///< not part of the current (or last) homing
  kWaiting = 1,    ///< in the set, its group has not started
  kClearance = 2,  ///< moving off the stop side before the search
  kSearch = 3,     ///< moving towards the stop
  kBackoff = 4,    ///< stop found, offset set, moving to the home position
  kDone = 5,       ///< referenced by this homing
  kFailed = 6,     ///< homing ended in FAULT on this joint
};

[[nodiscard]] constexpr const char* toString(HomingPhase p) noexcept {
  switch (p) {
    case HomingPhase::kIdle:
      return "idle";
    case HomingPhase::kWaiting:
      return "waiting";
    case HomingPhase::kClearance:
      return "clearance";
    case HomingPhase::kSearch:
      return "search";
    case HomingPhase::kBackoff:
      return "backoff";
    case HomingPhase::kDone:
      return "done";
    case HomingPhase::kFailed:
      return "failed";
  }
  return "unknown";
}

/// One joint's measurement, as the sequencer needs it (controller frame:
/// decoded angle plus the offsets set so far).
struct HomingInput {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;  ///< filtered
  double current_a = 0.0;       ///< measured motor current
};

class HomingSequencer {
 public:
  /// What one cycle decided.
  struct Step {
    bool finished = false;               ///< every joint of the set is done
    FaultCode fault = FaultCode::kNone;  ///< kHomingNoStop / kHomingJammed, else none
    std::uint32_t fault_joint = 0;
    /// Joints whose stop was found this cycle, and the offset to add, rad.
    std::uint32_t shifted_mask = 0;
    hal::JointVector shift_rad{};
  };

  HomingSequencer() = default;
  /// Non-RT. Copies the homing parameters and the group order of `config`;
  /// `period_s` > 0.
  HomingSequencer(const hal::RobotConfig& config, double period_s);

  /// True when actuator `i` has a homing method the sequencer runs (hard
  /// stop, or the absolute check).
  [[nodiscard]] bool homeable(std::uint32_t i) const noexcept;
  /// The joints `mask` asks for (0: every homeable joint) that are homeable.
  [[nodiscard]] std::uint32_t effectiveMask(std::uint32_t mask) const noexcept;

  /// RT. Starts homing the joints of effectiveMask(mask) from the measured
  /// `inputs` (joint_count entries); every other joint holds where it is.
  void start(std::uint32_t mask, const hal::PerJoint<HomingInput>& inputs) noexcept;
  /// RT. Stops without finishing (disable, fault): joints in progress are
  /// marked failed when `failed_joint` names one, else left as they were.
  void abort(FaultCode fault, std::uint32_t failed_joint) noexcept;

  /// RT. One cycle at the measured `inputs`: fills `references` (every joint)
  /// and returns what happened.
  [[nodiscard]] Step step(const hal::PerJoint<HomingInput>& inputs,
                          hal::PerJoint<JointReference>& references) noexcept;

  [[nodiscard]] HomingPhase phase(std::uint32_t i) const noexcept { return phase_[i]; }
  /// Cycles since start() of the last homing, and when each joint got done.
  [[nodiscard]] std::uint64_t cycles() const noexcept { return cycles_; }
  [[nodiscard]] std::uint64_t doneCycle(std::uint32_t i) const noexcept { return done_cycle_[i]; }
  /// The homing's set (effectiveMask of the last start).
  [[nodiscard]] std::uint32_t activeMask() const noexcept { return active_mask_; }

 private:
  struct Joint {
    hal::HomingConfig config;
    double window_low_rad = 0.0;  // absolute: limits widened by plausibility_rad
    double window_high_rad = 0.0;
    double lead_rad = 0.0;               // how far the search reference may run ahead
    std::uint32_t stop_cycles = 1;       // stop_time_s in cycles
    std::uint32_t clearance_cycles = 1;  // the moves' time bounds
    std::uint32_t search_cycles = 1;
    std::uint32_t backoff_cycles = 1;
  };

  void startGroup(const hal::PerJoint<HomingInput>& inputs) noexcept;
  /// Moves joint i's reference one cycle towards `target_rad`; true once it is there.
  bool moveTowards(std::uint32_t i, double target_rad, double position_rad) noexcept;
  [[nodiscard]] bool stopCondition(std::uint32_t i, const HomingInput& in) const noexcept;

  std::uint32_t joint_count_ = 0;
  double period_s_ = 0.002;
  std::uint32_t settle_cycles_ = 1;
  hal::PerJoint<Joint> joints_{};
  // Group order: group g is members group_start_[g] .. group_start_[g + 1] - 1 of order_.
  hal::PerJoint<std::uint32_t> order_{};
  std::uint32_t order_count_ = 0;
  hal::PerJoint<std::uint32_t> group_start_{};  // one entry per group, plus the end
  std::uint32_t group_count_ = 0;

  // The running homing.
  std::uint32_t active_mask_ = 0;
  std::uint32_t group_ = 0;
  std::uint64_t cycles_ = 0;
  hal::PerJoint<HomingPhase> phase_{};
  hal::PerJoint<double> reference_rad_{};
  hal::PerJoint<double> target_rad_{};
  hal::PerJoint<double> search_start_rad_{};
  hal::PerJoint<std::uint32_t> condition_cycles_{};  // consecutive cycles the stop condition held
  hal::PerJoint<std::uint32_t> settled_cycles_{};
  hal::PerJoint<std::uint32_t> move_cycles_{};  // cycles in the current move
  hal::PerJoint<std::uint64_t> done_cycle_{};
};

}  // namespace skillsynth::rt
