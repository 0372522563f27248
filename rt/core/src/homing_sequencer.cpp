#include "skillsynth/rt/homing_sequencer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace skillsynth::rt {
namespace {

constexpr double kSettleS = 0.1;     // a move's reference has arrived this long: the move is over
constexpr double kMoveSlackS = 0.5;  // added to each move's time bound

std::uint32_t moveBoundCycles(double distance_rad, double speed_rad_s, double period_s) {
  const double s = 1.5 * distance_rad / speed_rad_s + kSettleS + kMoveSlackS;
  return static_cast<std::uint32_t>(std::ceil(std::min(s, 3600.0) / period_s));
}

std::uint32_t bit(std::uint32_t i) noexcept {
  return std::uint32_t{1} << i;
}

}  // namespace

HomingSequencer::HomingSequencer(const hal::RobotConfig& config, double period_s)
    : joint_count_(static_cast<std::uint32_t>(config.actuators.size())), period_s_(period_s) {
  if (config.actuators.size() > hal::kMaxJoints || !(period_s > 0.0)) {
    throw std::invalid_argument("HomingSequencer: robot '" + config.name +
                                "': too many actuators or no period");
  }
  settle_cycles_ = static_cast<std::uint32_t>(std::ceil(kSettleS / period_s));
  for (std::uint32_t i = 0; i < joint_count_; ++i) {
    const hal::ActuatorConfig& a = config.actuators[i];
    Joint& j = joints_[i];
    j.config = a.homing;
    // Far enough ahead for the PD to reach the homing current, not so far
    // that a blocked joint's reference runs away from it.
    j.lead_rad =
        a.gains.kp_a_per_rad > 0.0 ? 1.5 * a.homing.current_limit_a / a.gains.kp_a_per_rad : 0.1;
    j.window_low_rad = a.limits.position_min_rad - a.homing.plausibility_rad;
    j.window_high_rad = a.limits.position_max_rad + a.homing.plausibility_rad;
    j.clearance_cycles = moveBoundCycles(a.homing.clearance_rad, a.homing.speed_rad_s, period_s);
    j.search_cycles = moveBoundCycles(a.homing.max_travel_rad, a.homing.speed_rad_s, period_s);
    j.backoff_cycles = moveBoundCycles(a.homing.backoff_rad, a.homing.speed_rad_s, period_s);
    j.stop_cycles = std::max<std::uint32_t>(
        1, static_cast<std::uint32_t>(std::ceil(a.homing.stop_time_s / period_s - 1e-9)));
  }
  // The configured groups first, then every other homeable joint as one last group.
  std::uint32_t grouped = 0;
  for (const std::vector<std::size_t>& group : config.homing_sequence) {
    group_start_[group_count_++] = order_count_;
    for (const std::size_t i : group) {
      if (i < joint_count_ && homeable(static_cast<std::uint32_t>(i))) {
        order_[order_count_++] = static_cast<std::uint32_t>(i);
        grouped |= bit(static_cast<std::uint32_t>(i));
      }
    }
  }
  const std::uint32_t rest_start = order_count_;
  for (std::uint32_t i = 0; i < joint_count_; ++i) {
    if (homeable(i) && (grouped & bit(i)) == 0) {
      order_[order_count_++] = i;
    }
  }
  if (order_count_ > rest_start) {
    group_start_[group_count_++] = rest_start;
  }
  group_start_[group_count_] = order_count_;
}

bool HomingSequencer::homeable(std::uint32_t i) const noexcept {
  return i < joint_count_ && (joints_[i].config.method == hal::HomingMethod::kHardStop ||
                              joints_[i].config.method == hal::HomingMethod::kAbsolute);
}

std::uint32_t HomingSequencer::effectiveMask(std::uint32_t mask) const noexcept {
  std::uint32_t out = 0;
  for (std::uint32_t i = 0; i < joint_count_; ++i) {
    if (homeable(i) && (mask == 0 || (mask & bit(i)) != 0)) {
      out |= bit(i);
    }
  }
  return out;
}

void HomingSequencer::start(std::uint32_t mask, const hal::PerJoint<HomingInput>& inputs) noexcept {
  active_mask_ = effectiveMask(mask);
  group_ = 0;
  cycles_ = 0;
  for (std::uint32_t i = 0; i < joint_count_; ++i) {
    phase_[i] = (active_mask_ & bit(i)) != 0 ? HomingPhase::kWaiting : HomingPhase::kIdle;
    reference_rad_[i] = inputs[i].position_rad;
    condition_cycles_[i] = 0;
    settled_cycles_[i] = 0;
    done_cycle_[i] = 0;
  }
  startGroup(inputs);
}

void HomingSequencer::startGroup(const hal::PerJoint<HomingInput>& inputs) noexcept {
  for (; group_ < group_count_; ++group_) {
    bool any = false;
    for (std::uint32_t k = group_start_[group_]; k < group_start_[group_ + 1]; ++k) {
      const std::uint32_t i = order_[k];
      if (phase_[i] != HomingPhase::kWaiting) {
        continue;
      }
      any = true;
      const hal::HomingConfig& h = joints_[i].config;
      reference_rad_[i] = inputs[i].position_rad;
      target_rad_[i] = inputs[i].position_rad - h.direction * h.clearance_rad;
      search_start_rad_[i] = inputs[i].position_rad;
      condition_cycles_[i] = 0;
      settled_cycles_[i] = 0;
      move_cycles_[i] = 0;
      const bool absolute = h.method == hal::HomingMethod::kAbsolute;
      phase_[i] =
          h.clearance_rad > 0.0 && !absolute ? HomingPhase::kClearance : HomingPhase::kSearch;
    }
    if (any) {
      return;
    }
  }
}

void HomingSequencer::abort(FaultCode fault, std::uint32_t failed_joint) noexcept {
  for (std::uint32_t i = 0; i < joint_count_; ++i) {
    const bool moving = phase_[i] == HomingPhase::kClearance || phase_[i] == HomingPhase::kSearch ||
                        phase_[i] == HomingPhase::kBackoff || phase_[i] == HomingPhase::kWaiting;
    if (moving && fault != FaultCode::kNone && i == failed_joint) {
      phase_[i] = HomingPhase::kFailed;
    } else if (moving) {
      phase_[i] = HomingPhase::kIdle;
    }
  }
  group_ = group_count_;
}

bool HomingSequencer::moveTowards(std::uint32_t i, double target_rad,
                                  double position_rad) noexcept {
  const Joint& j = joints_[i];
  const double max_step = j.config.speed_rad_s * period_s_;
  double& ref = reference_rad_[i];
  ref += std::clamp(target_rad - ref, -max_step, max_step);
  // Never further ahead of the joint than the lead: a blocked joint is pushed
  // with the homing current, not wound up against its stop.
  ref = std::clamp(ref, position_rad - j.lead_rad, position_rad + j.lead_rad);
  return std::abs(target_rad - ref) <= 1e-12;
}

bool HomingSequencer::stopCondition(std::uint32_t i, const HomingInput& in) const noexcept {
  const hal::HomingConfig& h = joints_[i].config;
  return std::abs(in.current_a) >= h.stop_current_a &&
         std::abs(in.velocity_rad_s) <= h.stop_velocity_rad_s;
}

HomingSequencer::Step HomingSequencer::step(const hal::PerJoint<HomingInput>& inputs,
                                            hal::PerJoint<JointReference>& references) noexcept {
  Step result;
  ++cycles_;
  for (std::uint32_t i = 0; i < joint_count_; ++i) {
    const HomingInput& in = inputs[i];
    const hal::HomingConfig& h = joints_[i].config;
    const double d = static_cast<double>(h.direction);
    const double speed = d * h.speed_rad_s;
    switch (phase_[i]) {
      case HomingPhase::kClearance: {
        const bool arrived = moveTowards(i, target_rad_[i], in.position_rad);
        condition_cycles_[i] = stopCondition(i, in) ? condition_cycles_[i] + 1 : 0;
        settled_cycles_[i] = arrived ? settled_cycles_[i] + 1 : 0;
        const bool blocked = condition_cycles_[i] >= joints_[i].stop_cycles ||
                             ++move_cycles_[i] > joints_[i].clearance_cycles;
        if (blocked || settled_cycles_[i] >= settle_cycles_) {
          // Free or blocked by the other stop: the search starts here.
          search_start_rad_[i] = in.position_rad;
          reference_rad_[i] = in.position_rad;
          condition_cycles_[i] = 0;
          move_cycles_[i] = 0;
          phase_[i] = HomingPhase::kSearch;
        }
        references[i] = {reference_rad_[i], arrived ? 0.0 : -speed, 0.0};
        break;
      }
      case HomingPhase::kSearch: {
        if (h.method == hal::HomingMethod::kAbsolute) {
          // No motion: the absolute angle is plausible, or the offset is wrong.
          references[i] = {reference_rad_[i], 0.0, 0.0};
          if (!(in.position_rad >= joints_[i].window_low_rad &&
                in.position_rad <= joints_[i].window_high_rad)) {
            phase_[i] = HomingPhase::kFailed;
            result.fault = FaultCode::kHomingOffsetImplausible;
            result.fault_joint = i;
            return result;
          }
          phase_[i] = HomingPhase::kDone;
          done_cycle_[i] = cycles_;
          break;
        }
        const double travel = d * (in.position_rad - search_start_rad_[i]);
        condition_cycles_[i] = stopCondition(i, in) ? condition_cycles_[i] + 1 : 0;
        if (condition_cycles_[i] >= joints_[i].stop_cycles) {
          if (travel < h.min_travel_rad) {
            phase_[i] = HomingPhase::kFailed;
            result.fault = FaultCode::kHomingJammed;
            result.fault_joint = i;
            references[i] = {in.position_rad, 0.0, 0.0};
            return result;
          }
          // Pressed on the stop: from now on this position reads stop_angle_rad.
          const double shift = h.stop_angle_rad - in.position_rad;
          result.shifted_mask |= bit(i);
          result.shift_rad[i] = shift;
          reference_rad_[i] = h.stop_angle_rad;
          target_rad_[i] = h.stop_angle_rad - d * h.backoff_rad;
          settled_cycles_[i] = 0;
          move_cycles_[i] = 0;
          phase_[i] = HomingPhase::kBackoff;
          references[i] = {reference_rad_[i], 0.0, 0.0};
          break;
        }
        if (!(travel <= h.max_travel_rad) || ++move_cycles_[i] > joints_[i].search_cycles) {
          phase_[i] = HomingPhase::kFailed;
          result.fault = FaultCode::kHomingNoStop;
          result.fault_joint = i;
          references[i] = {in.position_rad, 0.0, 0.0};
          return result;
        }
        // The search never ends on its own: the target is beyond any stop.
        moveTowards(i, reference_rad_[i] + d * 1e3, in.position_rad);
        references[i] = {reference_rad_[i], speed, 0.0};
        break;
      }
      case HomingPhase::kBackoff: {
        const bool arrived = moveTowards(i, target_rad_[i], in.position_rad);
        settled_cycles_[i] = arrived ? settled_cycles_[i] + 1 : 0;
        if (++move_cycles_[i] > joints_[i].backoff_cycles) {
          phase_[i] = HomingPhase::kFailed;  // it cannot leave its stop
          result.fault = FaultCode::kHomingJammed;
          result.fault_joint = i;
          references[i] = {in.position_rad, 0.0, 0.0};
          return result;
        }
        if (settled_cycles_[i] >= settle_cycles_) {
          phase_[i] = HomingPhase::kDone;
          done_cycle_[i] = cycles_;
        }
        references[i] = {reference_rad_[i], arrived ? 0.0 : -speed, 0.0};
        break;
      }
      case HomingPhase::kIdle:
      case HomingPhase::kWaiting:
      case HomingPhase::kDone:
      case HomingPhase::kFailed:
        references[i] = {reference_rad_[i], 0.0, 0.0};
        break;
    }
  }
  // The group is over once none of its joints still moves (a joint done this
  // cycle lets the next group start in the same cycle).
  bool group_busy = false;
  for (std::uint32_t i = 0; i < joint_count_; ++i) {
    group_busy = group_busy || phase_[i] == HomingPhase::kClearance ||
                 phase_[i] == HomingPhase::kSearch || phase_[i] == HomingPhase::kBackoff;
  }
  if (!group_busy) {
    ++group_;
    startGroup(inputs);
    result.finished = group_ >= group_count_;
  }
  return result;
}

}  // namespace skillsynth::rt
