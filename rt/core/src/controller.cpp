// The per-cycle composition: decode -> faults -> supervisor -> reference -> PD
// -> encode. Each step is one of the small pieces; this file only wires them.

#include "skillsynth/rt/controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "skillsynth/hal/conversions.hpp"
#include "skillsynth/rt/enable_ramp.hpp"
#include "skillsynth/rt/fault_monitor.hpp"
#include "skillsynth/rt/homing_sequencer.hpp"
#include "skillsynth/rt/joint_reference.hpp"
#include "skillsynth/rt/pd_controller.hpp"
#include "skillsynth/rt/reference_limiter.hpp"
#include "skillsynth/rt/safety_supervisor.hpp"
#include "skillsynth/rt/setpoint_interpolator.hpp"
#include "skillsynth/rt/velocity_filter.hpp"

namespace skillsynth::rt {
namespace {

// Loader-validated times are at most an hour; the clamp keeps llround defined
// for a config built in code.
std::int64_t secondsToNs(double s) {
  return static_cast<std::int64_t>(std::llround(std::clamp(s, 0.0, 1e9) * 1e9));
}

// A stream's stamps may not leap further than this between two setpoints.
constexpr std::int64_t kMaxStampLeapNs = 3'600'000'000'000;

// Cycles of outage after which the counter may have moved half its range at
// twice the velocity limit: the unwrap can no longer tell which way it went.
std::uint32_t bridgeableCycles(const hal::ActuatorConfig& a, double period_s) {
  const double rad_per_count = std::abs(hal::EncoderDecoder(a.encoder).radPerCount());
  const double half_range = std::ldexp(1.0, static_cast<int>(a.encoder.counter_bits) - 1);
  const double counts_per_cycle = 2.0 * a.limits.velocity_max_rad_s * period_s / rad_per_count;
  const double cycles = std::floor(half_range / std::max(counts_per_cycle, 1e-9));
  return static_cast<std::uint32_t>(std::clamp(cycles, 1.0, 1e9));
}

void checkConfig(const hal::RobotConfig& config) {
  const std::string who = "robot '" + config.name + "': ";
  if (config.actuators.size() > hal::kMaxJoints) {
    throw std::invalid_argument(who + std::to_string(config.actuators.size()) +
                                " actuators, at most " + std::to_string(hal::kMaxJoints));
  }
  if (config.period_ns <= 0) {
    throw std::invalid_argument(who + "period_ns must be positive");
  }
  if (!(config.velocity_filter_hz > 0.0)) {
    throw std::invalid_argument(who + "velocity_filter_hz must be positive");
  }
}

}  // namespace

struct Controller::Impl {
  Impl(const hal::RobotConfig& config, const ControllerOptions& options)
      : joint_count(static_cast<std::uint32_t>(config.actuators.size())),
        setpoint_timeout_ns(secondsToNs(config.safety.setpoint_timeout_s)),
        lost_frame_tolerance(config.safety.lost_frame_tolerance),
        period_s(static_cast<double>(config.period_ns) * 1e-9),
        interpolator(options.interpolation, joint_count, setpoint_timeout_ns),
        ramp(config.safety.enable_ramp_s),
        monitor(config),
        homing(config, period_s) {
    decoders.reserve(joint_count);
    for (std::uint32_t i = 0; i < joint_count; ++i) {
      const hal::ActuatorConfig& a = config.actuators[i];
      decoders.emplace_back(a.encoder);
      adc[i] = a.adc;
      output[i] = a.output;
      filters[i] = VelocityFilter(config.velocity_filter_hz, period_s);
      const PdGains gains{a.gains.kp_a_per_rad, a.gains.kd_a_s_per_rad};
      const double hold_kd = config.safety.hold_damping_a_s_per_rad > 0.0
                                 ? config.safety.hold_damping_a_s_per_rad
                                 : a.gains.kd_a_s_per_rad;
      tracking[i] = PdController(gains, a.limits.current_max_a);
      // Homing moves: the same PD law and gains, pushing no harder than the
      // homing current (the push on the stop).
      homing_pd[i] = PdController(
          gains, homing.homeable(i) ? a.homing.current_limit_a : a.limits.current_max_a);
      holding[i] = PdController(PdGains{a.gains.kp_a_per_rad, hold_kd}, a.limits.current_max_a);
      limiters[i] = ReferenceLimiter(a.limits.velocity_max_rad_s,
                                     hal::accelerationMaxRadS2(a.limits), period_s);
      feedforward_max_a[i] = a.limits.current_max_a;
      bridge_cycles[i] = bridgeableCycles(a, period_s);
      // Only a joint without a homing method trusts its counter at start;
      // the backend may vouch for the others (setReferencedAtStart).
      trusts_counter[i] = a.homing.method == hal::HomingMethod::kNone;
      homing_method[i] = a.homing.method;
      window_low_rad[i] = a.limits.position_min_rad - a.homing.plausibility_rad;
      window_high_rad[i] = a.limits.position_max_rad + a.homing.plausibility_rad;
      position_known[i] = trusts_counter[i];
    }
  }

  void decode(const hal::SensorFrame& sensors, hal::HalStatus hal_status,
              std::int64_t now_ns) noexcept;
  [[nodiscard]] bool allPositionsKnown() const noexcept;
  [[nodiscard]] bool anyReferenceLost() const noexcept;
  [[nodiscard]] bool anyOffsetImplausible() const noexcept;
  void superviseHoming() noexcept;
  void shiftReference(std::uint32_t i, double shift_rad) noexcept;
  void publishReferencing() noexcept;
  void checkFaults(hal::HalStatus hal_status, const CycleTiming& timing,
                   std::int64_t now_ns) noexcept;
  void takeSetpoint(std::int64_t now_ns) noexcept;
  void superviseStream(std::int64_t now_ns) noexcept;
  void computeCommand(std::int64_t now_ns) noexcept;

  // Fixed after construction.
  std::uint32_t joint_count;
  std::int64_t setpoint_timeout_ns;
  std::uint32_t lost_frame_tolerance;
  double period_s;
  std::vector<hal::EncoderDecoder> decoders;  // sized once, never grows
  hal::PerJoint<hal::AdcConfig> adc{};
  hal::PerJoint<hal::OutputConfig> output{};
  hal::PerJoint<VelocityFilter> filters{};
  hal::PerJoint<PdController> tracking{};
  hal::PerJoint<PdController> holding{};
  hal::PerJoint<ReferenceLimiter> limiters{};
  hal::JointVector feedforward_max_a{};
  hal::JointVector safe_output{};
  hal::PerJoint<std::uint32_t> bridge_cycles{};
  hal::PerJoint<bool> trusts_counter{};  // homing method none: the counter reads the angle
  hal::PerJoint<hal::HomingMethod> homing_method{};
  hal::PerJoint<bool> stored_offset{};  // absolute: an offset was stored, checked at first read
  hal::PerJoint<bool> offset_implausible{};  // ... and it put the joint outside its window
  hal::JointVector window_low_rad{};         // absolute: limits widened by plausibility_rad
  hal::JointVector window_high_rad{};
  hal::PerJoint<PdController> homing_pd{};

  // The pieces with state.
  SetpointInterpolator interpolator;
  EnableRamp ramp;
  FaultMonitor monitor;
  SafetySupervisor supervisor;
  HomingSequencer homing;

  // Measurements of the last cycle.
  bool sensors_valid = false;                            // every actuator has delivered once
  hal::PerJoint<bool> have_data{};                       // this actuator has delivered once
  hal::PerJoint<std::int64_t> last_read_ns{};            // its sampling time of the last fresh read
  hal::PerJoint<hal::ActuatorStatus> actuator_status{};  // this cycle's, as the checks see it
  hal::PerJoint<std::uint32_t> lost_frames{};            // consecutive cycles without data
  // Referenced: the decoded angle plus offset_rad is the joint angle (homed,
  // or trusted at start). False until homed, and after an outage the unwrap
  // cannot bridge (reference_lost, reported as position_unknown).
  hal::PerJoint<bool> position_known{};
  hal::PerJoint<bool> reference_lost{};
  hal::PerJoint<bool> lost_this_cycle{};
  hal::JointVector offset_rad{};  // set by homing: added to the decoded angle
  hal::PerJoint<std::uint32_t> last_counts{};
  hal::PerJoint<JointMeasurement> measured{};
  hal::JointVector current_a{};

  // Setpoint stream.
  bool offer_pending = false;    // offered since the last cycle
  bool pending_is_hold = false;  // ... and it was an operator hold
  std::uint64_t pending_sequence = 0;
  std::int64_t pending_stamp_ns = 0;
  bool has_offer = false;       // any setpoint ever offered
  std::int64_t offered_ns = 0;  // RT time of the newest offer
  std::uint64_t in_force_sequence = 0;
  std::int64_t in_force_stamp_ns = 0;
  std::int64_t in_force_applied_ns = 0;
  std::uint64_t setpoints_applied = 0;
  std::uint64_t setpoints_refused = 0;
  std::uint64_t reference_limited_cycles = 0;
  bool stream_stamp_valid = false;  // stream_stamp_ns holds the stream's last stamp
  std::int64_t stream_stamp_ns = 0;

  // Supervisor bookkeeping.
  std::uint64_t seen_enable_epoch = 0;
  std::uint64_t seen_hold_epoch = 0;
  bool stream_active = false;  // since the last enable, a fresh stream is running
  hal::JointVector enable_start_rad{};
  hal::JointVector hold_rad{};
  std::uint64_t seen_homing_epoch = 0;
  std::uint32_t pending_home_mask = 0;  // the accepted home command's set
  bool homing_running = false;

  // This cycle's result.
  hal::PerJoint<JointReference> stream_ref{};
  hal::PerJoint<JointReference> reference{};
  hal::JointVector asked_rad{};  // reference before the limiter (the stream's ask)
  hal::JointVector command_a{};

  StatusSnapshot status{};
};

void Controller::Impl::decode(const hal::SensorFrame& sensors, hal::HalStatus hal_status,
                              std::int64_t now_ns) noexcept {
  // A whole-frame failure is every actuator's: a timeout delivered nothing
  // (lost frames, tolerated), any other failure is an error of the device.
  const bool frame_usable =
      hal_status == hal::HalStatus::kOk && sensors.actuator_count == joint_count;
  const hal::ActuatorStatus frame_status = hal_status == hal::HalStatus::kTimeout
                                               ? hal::ActuatorStatus::kNoData
                                               : hal::ActuatorStatus::kDeviceError;
  // The encoder difference spans the time since the actuator's previous
  // fresh read, measured between the frames' sampling stamps when the HAL
  // provides them: the wake-up jitter of the RT thread is not motion (a bench
  // mock samples on its simulated clock, a board on CLOCK_MONOTONIC).
  const std::int64_t sample_ns =
      sensors.stamp_ns != 0 ? static_cast<std::int64_t>(sensors.stamp_ns) : now_ns;
  bool all_have_data = true;
  for (std::uint32_t i = 0; i < joint_count; ++i) {
    const hal::ActuatorStatus st = frame_usable ? sensors.status[i] : frame_status;
    actuator_status[i] = st;
    JointMeasurement& m = measured[i];
    m.command_a = command_a[i];  // what the motor got during the cycle that ended
    if (st == hal::ActuatorStatus::kNoData || st == hal::ActuatorStatus::kDeviceError) {
      // Nothing usable: the last measurement stands, and it does not move.
      if (lost_frames[i] < std::numeric_limits<std::uint32_t>::max()) {
        ++lost_frames[i];
      }
      m.step_rad = 0.0;
      m.counts_changed = true;  // a lost frame is not a stuck encoder
      all_have_data = all_have_data && have_data[i];
      continue;
    }
    const std::uint32_t counts = sensors.encoder_counts[i];
    m.adc_saturated =
        st == hal::ActuatorStatus::kSaturated || hal::isAdcSaturated(adc[i], sensors.adc_codes[i]);
    current_a[i] = hal::currentFromAdcCode(adc[i], sensors.adc_codes[i]);
    monitor.trackCurrent(i, current_a[i]);
    const std::int64_t elapsed_ns = sample_ns - last_read_ns[i];
    const double elapsed_s = elapsed_ns > 0 ? static_cast<double>(elapsed_ns) * 1e-9 : period_s;
    last_read_ns[i] = sample_ns;
    const bool bridged = lost_frames[i] < bridge_cycles[i];
    if (!have_data[i] || !bridged) {
      // First data, or after an outage the unwrap cannot bridge: the counter
      // is taken as at start-up, and in the second case the angle is not
      // trusted until an operator re-references it (reset in DISABLED).
      if (have_data[i]) {
        position_known[i] = false;
        reference_lost[i] = true;
        lost_this_cycle[i] = true;
      }
      decoders[i].reset(counts);
      m.position_rad = decoders[i].positionRad() + offset_rad[i];
      if (!have_data[i] && stored_offset[i]) {
        // An absolute encoder with its stored offset: trusted if plausible.
        const bool plausible =
            m.position_rad >= window_low_rad[i] && m.position_rad <= window_high_rad[i];
        position_known[i] = plausible;
        offset_implausible[i] = !plausible;
      }
      filters[i].reset(m.position_rad);
      m.velocity_rad_s = 0.0;
      m.step_rad = 0.0;
      m.counts_changed = true;
    } else {
      const double q_rad = decoders[i].update(counts) + offset_rad[i];
      m.step_rad = q_rad - m.position_rad;
      m.position_rad = q_rad;
      m.velocity_rad_s = filters[i].update(q_rad, elapsed_s);
      m.counts_changed = counts != last_counts[i];
    }
    last_counts[i] = counts;
    lost_frames[i] = 0;
    have_data[i] = true;
  }
  if (all_have_data) {
    sensors_valid = true;
  }
}

bool Controller::Impl::anyReferenceLost() const noexcept {
  for (std::uint32_t i = 0; i < joint_count; ++i) {
    if (reference_lost[i]) {
      return true;
    }
  }
  return false;
}

bool Controller::Impl::anyOffsetImplausible() const noexcept {
  for (std::uint32_t i = 0; i < joint_count; ++i) {
    if (offset_implausible[i] && !position_known[i]) {
      return true;
    }
  }
  return false;
}

bool Controller::Impl::allPositionsKnown() const noexcept {
  for (std::uint32_t i = 0; i < joint_count; ++i) {
    if (!position_known[i]) {
      return false;
    }
  }
  return true;
}

void Controller::Impl::checkFaults(hal::HalStatus hal_status, const CycleTiming& timing,
                                   std::int64_t now_ns) noexcept {
  const SafetyState s = supervisor.state();
  if (s == SafetyState::kInit || s == SafetyState::kFault || s == SafetyState::kEstop) {
    monitor.resetTimers();
    return;
  }
  // Whole-HAL failures name no actuator (joint 0); a timeout is lost frames.
  if (hal_status == hal::HalStatus::kDeviceError || hal_status == hal::HalStatus::kNotStarted) {
    supervisor.raiseFault(FaultCode::kHalError, 0);
    return;
  }
  if (timing.clock_error) {
    supervisor.raiseFault(FaultCode::kClockError, 0);
    return;
  }
  if (monitor.stallFault(timing.late_ns)) {
    supervisor.raiseFault(FaultCode::kStall, 0);
    return;
  }
  if (monitor.overrunFault(timing.overrun)) {
    supervisor.raiseFault(FaultCode::kOverruns, 0);
    return;
  }
  const bool armed = supervisor.outputsActive();
  const bool tracking_state = s == SafetyState::kEnabled || s == SafetyState::kHold;
  for (std::uint32_t i = 0; i < joint_count; ++i) {
    const hal::ActuatorStatus st = actuator_status[i];
    if (st == hal::ActuatorStatus::kDeviceError && hal_status == hal::HalStatus::kOk) {
      supervisor.raiseFault(FaultCode::kHalError, i);
      return;
    }
    if (lost_frames[i] > lost_frame_tolerance) {
      supervisor.raiseFault(FaultCode::kLostFrames, i);
      return;
    }
    // Driving a joint whose angle is not known: only homing may, and an
    // outage in the middle of it loses what it has found.
    if ((tracking_state && !position_known[i]) || (armed && lost_this_cycle[i])) {
      supervisor.raiseFault(FaultCode::kPositionUnknown, i);
      return;
    }
    if (lost_frames[i] > 0) {
      continue;  // stale values: nothing new to judge
    }
    // The limits are in the joint's referenced frame: an unreferenced joint
    // (homing's search) and one pressed on its stop beyond them (homing's
    // back-off) are bounded by the homing travel instead.
    const HomingPhase phase = homing.phase(i);
    const bool homing_move = s == SafetyState::kHoming &&
                             (phase == HomingPhase::kClearance || phase == HomingPhase::kSearch ||
                              phase == HomingPhase::kBackoff);
    const bool check_position = position_known[i] && !homing_move;
    const FaultCode code = monitor.checkJoint(i, measured[i], armed, now_ns, check_position);
    if (code != FaultCode::kNone) {
      supervisor.raiseFault(code, i);
      return;
    }
  }
}

void Controller::Impl::takeSetpoint(std::int64_t now_ns) noexcept {
  if (!offer_pending) {
    return;
  }
  offer_pending = false;
  // Counted only where it can act: a setpoint in DISABLED, HOLD or FAULT is
  // received, not applied.
  if (supervisor.state() == SafetyState::kEnabled) {
    ++setpoints_applied;
  }
  in_force_sequence = pending_sequence;
  in_force_stamp_ns = pending_stamp_ns;
  in_force_applied_ns = now_ns;
  if (supervisor.state() == SafetyState::kEnabled) {
    stream_active = true;
  }
  if (pending_is_hold) {
    supervisor.requestHold();  // operator hold from the stream
  }
}

void Controller::Impl::superviseStream(std::int64_t now_ns) noexcept {
  const std::int64_t age_ns = has_offer ? now_ns - offered_ns : -1;
  if (supervisor.enableEpoch() != seen_enable_epoch) {
    // A new enable: start from the measured position; a stream counts as
    // running only if its newest setpoint is still fresh.
    seen_enable_epoch = supervisor.enableEpoch();
    for (std::uint32_t i = 0; i < joint_count; ++i) {
      enable_start_rad[i] = measured[i].position_rad;
    }
    stream_active = has_offer && age_ns <= setpoint_timeout_ns;
    ramp.stop();
    for (std::uint32_t i = 0; i < joint_count; ++i) {
      limiters[i].reset(measured[i].position_rad);
    }
  }
  if (supervisor.state() == SafetyState::kEnabled && stream_active &&
      age_ns > setpoint_timeout_ns) {
    supervisor.requestHold();  // watchdog
  }
  if (supervisor.holdEpoch() != seen_hold_epoch) {
    seen_hold_epoch = supervisor.holdEpoch();
    for (std::uint32_t i = 0; i < joint_count; ++i) {
      hold_rad[i] = measured[i].position_rad;
    }
  }
  status.setpoint_age_ns = age_ns;
}

void Controller::Impl::shiftReference(std::uint32_t i, double shift_rad) noexcept {
  offset_rad[i] += shift_rad;
  measured[i].position_rad += shift_rad;
  filters[i].reset(measured[i].position_rad);
  limiters[i].reset(measured[i].position_rad);
  hold_rad[i] += shift_rad;
  enable_start_rad[i] += shift_rad;
}

void Controller::Impl::publishReferencing() noexcept {
  std::uint32_t referenced = 0;
  for (std::uint32_t i = 0; i < joint_count; ++i) {
    referenced |= position_known[i] ? std::uint32_t{1} << i : 0U;
    status.homing_phase[i] = static_cast<std::uint8_t>(homing.phase(i));
    status.reference_offset_rad[i] = offset_rad[i];
  }
  status.referenced_mask = referenced;
  status.homing_mask = homing.activeMask();
}

void Controller::Impl::superviseHoming() noexcept {
  const bool homing_state = supervisor.state() == SafetyState::kHoming;
  if (homing_running && !homing_state) {
    // Left by disable, estop or a fault: the joints in progress stay unreferenced.
    homing.abort(supervisor.fault(), supervisor.faultJoint());
    homing_running = false;
  }
  if (!homing_state) {
    return;
  }
  hal::PerJoint<HomingInput> inputs{};
  for (std::uint32_t i = 0; i < joint_count; ++i) {
    inputs[i] = {measured[i].position_rad, measured[i].velocity_rad_s, current_a[i]};
  }
  if (supervisor.homingEpoch() != seen_homing_epoch) {
    seen_homing_epoch = supervisor.homingEpoch();
    homing.start(pending_home_mask, inputs);
    homing_running = true;
    for (std::uint32_t i = 0; i < joint_count; ++i) {
      limiters[i].reset(measured[i].position_rad);
      if ((homing.activeMask() >> i & 1U) != 0) {
        position_known[i] = false;  // re-homed: unreferenced until it is done
      }
    }
  }
  const HomingSequencer::Step step = homing.step(inputs, reference);
  for (std::uint32_t i = 0; i < joint_count; ++i) {
    if ((step.shifted_mask >> i & 1U) != 0) {
      shiftReference(i, step.shift_rad[i]);
    }
    if (homing.phase(i) == HomingPhase::kDone && !position_known[i]) {
      position_known[i] = true;
      reference_lost[i] = false;
      offset_implausible[i] = false;
    }
  }
  if (step.fault != FaultCode::kNone) {
    supervisor.raiseFault(step.fault, step.fault_joint);
    homing.abort(step.fault, step.fault_joint);
    homing_running = false;
  } else if (step.finished) {
    supervisor.homingFinished();
    homing_running = false;
  }
}

void Controller::Impl::computeCommand(std::int64_t now_ns) noexcept {
  const bool have_stream =
      interpolator.sample(now_ns, std::span<JointReference>(stream_ref.data(), joint_count));
  switch (supervisor.state()) {
    case SafetyState::kEnabled:
      if (stream_active && have_stream) {
        if (!ramp.started()) {
          ramp.start(now_ns);
        }
        const EnableRamp::Blend blend = ramp.at(now_ns);
        for (std::uint32_t i = 0; i < joint_count; ++i) {
          reference[i] = EnableRamp::blend(blend, enable_start_rad[i], stream_ref[i]);
        }
      } else {
        for (std::uint32_t i = 0; i < joint_count; ++i) {
          reference[i] = {enable_start_rad[i], 0.0, 0.0};
        }
      }
      {
        bool any_limited = false;
        for (std::uint32_t i = 0; i < joint_count; ++i) {
          bool limited = false;
          asked_rad[i] = reference[i].position_rad;
          reference[i] = limiters[i].step(reference[i], limited);
          any_limited = any_limited || limited;
          reference[i].feedforward_a =
              std::clamp(reference[i].feedforward_a, -feedforward_max_a[i], feedforward_max_a[i]);
          command_a[i] = tracking[i].currentA(reference[i], measured[i].position_rad,
                                              measured[i].velocity_rad_s);
        }
        if (any_limited) {
          ++reference_limited_cycles;
        }
      }
      break;
    case SafetyState::kHold:
      for (std::uint32_t i = 0; i < joint_count; ++i) {
        reference[i] = {hold_rad[i], 0.0, 0.0};
        asked_rad[i] = hold_rad[i];
        command_a[i] =
            holding[i].currentA(reference[i], measured[i].position_rad, measured[i].velocity_rad_s);
      }
      break;
    case SafetyState::kHoming:
      // superviseHoming() filled the references; the same limiter and PD law
      // as in ENABLED, clamped to each joint's homing current.
      for (std::uint32_t i = 0; i < joint_count; ++i) {
        bool limited = false;
        reference[i] = limiters[i].step(reference[i], limited);
        command_a[i] = homing_pd[i].currentA(reference[i], measured[i].position_rad,
                                             measured[i].velocity_rad_s);
      }
      break;
    case SafetyState::kInit:
    case SafetyState::kDisabled:
    case SafetyState::kFault:
    case SafetyState::kEstop:
      for (std::uint32_t i = 0; i < joint_count; ++i) {
        reference[i] = {measured[i].position_rad, 0.0, 0.0};
        asked_rad[i] = measured[i].position_rad;
        command_a[i] = 0.0;
      }
      break;
  }
}

Controller::Controller(const hal::RobotConfig& config, const ControllerOptions& options)
    : impl_((checkConfig(config), std::make_unique<Impl>(config, options))) {}

Controller::~Controller() = default;

namespace {

/// True when `kind` asks for what `state` already is: accepted without change
/// (a second estop, a disable while DISABLED), so a script's estop or
/// disable never fails for being repeated. A reset with nothing latched is
/// the same: no fault remains.
bool alreadyThere(CommandKind kind, SafetyState state) noexcept {
  switch (kind) {
    case CommandKind::kDisable:
      return state == SafetyState::kDisabled;
    case CommandKind::kHold:
      return state == SafetyState::kHold;
    case CommandKind::kEstop:
      return state == SafetyState::kEstop;
    case CommandKind::kReset:
      return state != SafetyState::kFault && state != SafetyState::kEstop;
    case CommandKind::kHome:  // a home while HOMING would restart it: refused
    case CommandKind::kEnable:
      // An enable while ENABLED is refused: it would not hand the stream to
      // a new owner, and the sender must learn that (disable first).
      return false;
  }
  return false;
}

}  // namespace

void Controller::applyCommand(const Command& command) noexcept {
  Impl& d = *impl_;
  const SafetyState before = d.supervisor.state();
  const bool known = d.allPositionsKnown();
  bool changed = false;
  CommandRefusal refusal = CommandRefusal::kNone;
  bool rereferenced = false;
  if (command.kind == CommandKind::kEnable && !known) {
    // Refused: a joint is not homed yet, or its angle was lost in an outage (see decode).
    refusal = d.anyReferenceLost()       ? CommandRefusal::kPositionUnknown
              : d.anyOffsetImplausible() ? CommandRefusal::kOffsetImplausible
                                         : CommandRefusal::kNotReferenced;
  } else if (command.kind == CommandKind::kReset && !known && before == SafetyState::kDisabled) {
    // The operator's re-reference of the joints that trust their counter
    // (no homing method): the counters as they read now are the angles. A
    // joint with a homing method needs `home`.
    for (std::uint32_t i = 0; i < d.joint_count; ++i) {
      if (d.trusts_counter[i] && !d.position_known[i]) {
        d.position_known[i] = true;
        d.reference_lost[i] = false;
        rereferenced = true;
      }
    }
    changed = rereferenced;
  } else {
    changed = d.supervisor.applyCommand(command.kind);
    if (changed && command.kind == CommandKind::kHome) {
      d.pending_home_mask = command.joint_mask;
    }
  }
  if (command.kind == CommandKind::kReset) {
    impl_->monitor.resetTimers();
  }
  CommandOutcome outcome;
  outcome.sequence = command.sequence;
  outcome.kind = static_cast<std::uint8_t>(command.kind);
  outcome.state = before;
  if (refusal != CommandRefusal::kNone) {
    outcome.refusal = refusal;
  } else {
    outcome.refusal = changed || alreadyThere(command.kind, before)
                          ? CommandRefusal::kNone
                          : CommandRefusal::kNotAllowedInState;
  }
  impl_->status.commands.record(outcome);
  impl_->status.enable_epoch = impl_->supervisor.enableEpoch();
  impl_->status.last_command_sequence = command.sequence;
  impl_->status.state = impl_->supervisor.state();
  impl_->status.fault = impl_->supervisor.fault();
  impl_->status.fault_joint = impl_->supervisor.faultJoint();
  impl_->publishReferencing();
}

void Controller::setSafeOutputs(const hal::CyclicIo& io) noexcept {
  for (std::uint32_t i = 0; i < impl_->joint_count; ++i) {
    impl_->safe_output[i] = io.safeOutput(i);
  }
}

void Controller::setStoredOffsets(const hal::StoredOffsets& offsets_rad) noexcept {
  Impl& d = *impl_;
  for (std::uint32_t i = 0; i < d.joint_count && i < offsets_rad.size(); ++i) {
    if (d.homing_method[i] == hal::HomingMethod::kAbsolute && offsets_rad[i]) {
      d.offset_rad[i] = *offsets_rad[i];
      d.stored_offset[i] = true;
    }
  }
  d.publishReferencing();
}

void Controller::setReferencedAtStart(const hal::CyclicIo& io) noexcept {
  Impl& d = *impl_;
  for (std::uint32_t i = 0; i < d.joint_count; ++i) {
    if (io.referencedAtStart(i)) {
      d.position_known[i] = true;
    }
  }
  d.publishReferencing();
}

void Controller::safeOutputs(hal::OutputFrame& outputs) const noexcept {
  outputs.actuator_count = impl_->joint_count;
  for (std::uint32_t i = 0; i < impl_->joint_count; ++i) {
    outputs.output[i] = impl_->safe_output[i];
  }
}

ActuatorHealth Controller::health(std::size_t i) const noexcept {
  const Impl& d = *impl_;
  if (i >= d.joint_count) {
    return {};
  }
  const auto j = static_cast<std::uint32_t>(i);
  const double budget = d.monitor.i2tBudgetA2s(j);
  return ActuatorHealth{d.lost_frames[i],
                        d.position_known[i],
                        d.monitor.filteredCurrentA(j),
                        budget > 0.0 ? d.monitor.i2tA2s(j) / budget : 0.0,
                        d.offset_rad[i],
                        d.homing.phase(j),
                        d.homing.doneCycle(j)};
}

bool Controller::offerSetpoint(const Setpoint& setpoint, std::int64_t now_ns) noexcept {
  Impl& d = *impl_;
  // A new enable starts a new stream, possibly from another host's clock.
  if (d.supervisor.enableEpoch() != d.seen_enable_epoch) {
    d.stream_stamp_valid = false;
  }
  // Stamps are CLOCK_MONOTONIC values: never negative, strictly increasing
  // within a stream, and no leap of more than an hour. Both operands are
  // non-negative, so the difference cannot overflow.
  const bool plausible =
      setpoint.stamp_ns >= 0 &&
      (!d.stream_stamp_valid || (setpoint.stamp_ns > d.stream_stamp_ns &&
                                 setpoint.stamp_ns - d.stream_stamp_ns <= kMaxStampLeapNs));
  if (!plausible) {
    ++d.setpoints_refused;
    d.status.setpoints_refused = d.setpoints_refused;
    return false;
  }
  d.stream_stamp_valid = true;
  d.stream_stamp_ns = setpoint.stamp_ns;
  d.has_offer = true;
  d.offered_ns = now_ns;
  d.offer_pending = true;
  d.pending_is_hold = setpoint.mode == SetpointMode::kHold;
  d.pending_sequence = setpoint.sequence;
  d.pending_stamp_ns = setpoint.stamp_ns;
  if (!d.pending_is_hold) {
    d.interpolator.push(setpoint, now_ns);
  }
  return true;
}

void Controller::cycle(const hal::SensorFrame& sensors, hal::HalStatus hal_status, bool overrun,
                       std::int64_t now_ns, hal::OutputFrame& outputs,
                       StateSample& state) noexcept {
  cycle(sensors, hal_status, CycleTiming{overrun, 0, false}, now_ns, outputs, state);
}

void Controller::cycle(const hal::SensorFrame& sensors, hal::HalStatus hal_status,
                       const CycleTiming& timing, std::int64_t now_ns, hal::OutputFrame& outputs,
                       StateSample& state) noexcept {
  Impl& d = *impl_;
  ++d.status.cycles;
  if (timing.overrun) {
    ++d.status.overruns;
  }
  d.decode(sensors, hal_status, now_ns);
  if (d.sensors_valid) {
    d.supervisor.sensorsValid();
  }
  d.checkFaults(hal_status, timing, now_ns);
  d.takeSetpoint(now_ns);
  d.superviseStream(now_ns);
  d.superviseHoming();
  d.computeCommand(now_ns);
  for (std::uint32_t i = 0; i < d.joint_count; ++i) {
    d.lost_this_cycle[i] = false;
  }

  const bool active = d.supervisor.outputsActive();
  outputs.actuator_count = d.joint_count;
  for (std::uint32_t i = 0; i < d.joint_count; ++i) {
    outputs.output[i] =
        active ? hal::outputFromCurrent(d.output[i], d.command_a[i]) : d.safe_output[i];
  }

  state.cycle = d.status.cycles;
  state.stamp_ns = now_ns;
  state.joint_count = d.joint_count;
  state.state = d.supervisor.state();
  for (std::uint32_t i = 0; i < d.joint_count; ++i) {
    state.position_rad[i] = d.measured[i].position_rad;
    state.velocity_rad_s[i] = d.measured[i].velocity_rad_s;
    state.current_a[i] = d.current_a[i];
    state.command_a[i] = d.command_a[i];
    state.reference_rad[i] = d.reference[i].position_rad;
    state.setpoint_rad[i] = d.asked_rad[i];
  }
  state.setpoint_sequence = d.in_force_sequence;
  state.setpoint_stamp_ns = d.in_force_stamp_ns;
  state.setpoint_applied_ns = d.in_force_applied_ns;

  d.status.state = d.supervisor.state();
  d.status.fault = d.supervisor.fault();
  d.status.fault_joint = d.supervisor.faultJoint();
  d.status.setpoints_applied = d.setpoints_applied;
  d.status.setpoints_refused = d.setpoints_refused;
  d.status.reference_limited_cycles = d.reference_limited_cycles;
  d.publishReferencing();
}

const StatusSnapshot& Controller::status() const noexcept {
  return impl_->status;
}

std::size_t Controller::actuatorCount() const noexcept {
  return impl_->joint_count;
}

}  // namespace skillsynth::rt
