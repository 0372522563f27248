#pragma once
// One robot's control law for one cycle: decode sensors -> supervisor ->
// setpoint interpolation -> PD -> encode outputs. Pure computation: no clock,
// no I/O, no allocation after construction, noexcept. The cyclic executive
// (skillsynth/rt/cyclic_executive.hpp) calls it; tests and benchmarks call it directly.

#include <cstdint>
#include <memory>

#include "skillsynth/hal/hardware_interface.hpp"
#include "skillsynth/hal/robot_config.hpp"
#include "skillsynth/hal/stored_offsets.hpp"
#include "skillsynth/rt/controller_channels.hpp"
#include "skillsynth/rt/homing_sequencer.hpp"

namespace skillsynth::rt {

enum class InterpolationMode : std::uint8_t {
  kHold = 0,    ///< zero-order hold: a prepared trajectory's kicks stay steps
  kLinear = 1,  ///< linear between the last two setpoints (one setpoint of delay)
};

struct ControllerOptions {
  InterpolationMode interpolation = InterpolationMode::kHold;
};

/// How the executive found this cycle's timing.
struct CycleTiming {
  bool overrun = false;      ///< the previous cycle ended past this cycle's deadline
  std::int64_t late_ns = 0;  ///< start later than the period slot: skipped periods + wake-up
  bool clock_error = false;  ///< the sleep to this deadline failed (not an interruption)
};

/// Per-actuator view the status does not carry (tests, reports).
struct ActuatorHealth {
  std::uint32_t lost_frames = 0;  ///< consecutive cycles without data now
  /// Referenced: false until homed (a joint with a homing method the backend
  /// does not vouch for), and after an outage the unwrap cannot bridge.
  bool position_known = true;
  double filtered_current_a = 0.0;    ///< the current limit's filtered current
  double i2t_fraction = 0.0;          ///< spent share of the I2t budget (1 = FAULT)
  double reference_offset_rad = 0.0;  ///< what homing added to the decoded angle
  HomingPhase homing_phase = HomingPhase::kIdle;
  std::uint64_t homing_done_cycle = 0;  ///< cycle of the homing it got done in (0: not)
};

class Controller {
 public:
  /// Allocates everything the controller will ever use. Non-RT; throws
  /// std::invalid_argument when the config has more than kMaxJoints actuators.
  Controller(const hal::RobotConfig& config, const ControllerOptions& options);
  ~Controller();
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  /// RT thread. Applies an operator command: ack'd in status().last_command_sequence,
  /// accepted or refused (and why) in status().commands.
  void applyCommand(const Command& command) noexcept;

  /// RT thread. Offers the newest validated setpoint, received at `now_ns`.
  /// Its stamp must be later than the previous setpoint's of the same stream
  /// (the stream restarts at every enable) and not further than an hour
  /// ahead; otherwise it is refused (counted in status().setpoints_refused)
  /// and false is returned.
  bool offerSetpoint(const Setpoint& setpoint, std::int64_t now_ns) noexcept;

  /// Non-RT, before the loop runs. The backend's safe output per actuator
  /// (device units), written in every state without active control.
  void setSafeOutputs(const hal::CyclicIo& io) noexcept;

  /// Non-RT, before the loop runs. Joints whose angle the backend already
  /// knows at start (CyclicIo::referencedAtStart) count as referenced; the
  /// others with a homing method wait for `home`.
  void setReferencedAtStart(const hal::CyclicIo& io) noexcept;

  /// Non-RT, before the loop runs. The offsets stored by `skillsynth home
  /// --save` (one per actuator, in order): each joint with
  /// homing.method absolute takes its own, and is referenced at its first
  /// read if the angle then lies within its limits widened by
  /// homing.plausibility_rad (else enable is refused: offset_implausible).
  /// Other joints ignore theirs (an incremental counter's offset does not
  /// survive a power cycle).
  void setStoredOffsets(const hal::StoredOffsets& offsets_rad) noexcept;

  /// RT thread. One cycle at time `now_ns` (CLOCK_MONOTONIC or simulated):
  /// reads `sensors`, writes `outputs` (zero in every state but ENABLED/HOLD)
  /// and fills `state`. `hal_status` is the read's result; `overrun` says the
  /// executive found this cycle late.
  void cycle(const hal::SensorFrame& sensors, hal::HalStatus hal_status, bool overrun,
             std::int64_t now_ns, hal::OutputFrame& outputs, StateSample& state) noexcept;
  /// RT thread. The same with the executive's full timing (stall, clock error).
  void cycle(const hal::SensorFrame& sensors, hal::HalStatus hal_status, const CycleTiming& timing,
             std::int64_t now_ns, hal::OutputFrame& outputs, StateSample& state) noexcept;

  /// RT thread. Writes the safe output of every actuator into `outputs` (the
  /// executive's last cycle before the HAL is stopped).
  void safeOutputs(hal::OutputFrame& outputs) const noexcept;

  /// Any time between cycles. Health of actuator `i` (< actuatorCount()).
  [[nodiscard]] ActuatorHealth health(std::size_t i) const noexcept;

  /// The supervisor's view after the last cycle (latency fields left to the executive).
  [[nodiscard]] const StatusSnapshot& status() const noexcept;

  [[nodiscard]] std::size_t actuatorCount() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace skillsynth::rt
