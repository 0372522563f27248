#pragma once
// One robot's control law for one cycle: decode sensors -> supervisor ->
// setpoint interpolation -> PD -> encode outputs. Pure computation: no clock,
// no I/O, no allocation after construction, noexcept. The cyclic executive
// (rt/cyclic_executive.hpp) calls it; tests and benchmarks call it directly.

#include <cstdint>
#include <memory>

#include "skillsynth/hal/hardware_interface.hpp"
#include "skillsynth/hal/robot_config.hpp"
#include "skillsynth/rt/controller_channels.hpp"

namespace skillsynth::rt {

enum class InterpolationMode : std::uint8_t {
  kHold = 0,    ///< zero-order hold: a prepared trajectory's kicks stay steps
  kLinear = 1,  ///< linear between the last two setpoints (one setpoint of delay)
};

struct ControllerOptions {
  InterpolationMode interpolation = InterpolationMode::kHold;
};

class Controller {
 public:
  /// Allocates everything the controller will ever use. Non-RT; throws
  /// std::invalid_argument when the config has more than kMaxJoints actuators.
  Controller(const hal::RobotConfig& config, const ControllerOptions& options);
  ~Controller();
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  /// RT thread. Applies an operator command (ack'd in status().last_command_sequence).
  void applyCommand(const Command& command) noexcept;

  /// RT thread. Offers the newest validated setpoint, received at `now_ns`.
  void offerSetpoint(const Setpoint& setpoint, std::int64_t now_ns) noexcept;

  /// RT thread. One cycle at time `now_ns` (CLOCK_MONOTONIC or simulated):
  /// reads `sensors`, writes `outputs` (zero in every state but ENABLED/HOLD)
  /// and fills `state`. `hal_status` is the read's result; `overrun` says the
  /// executive found this cycle late.
  void cycle(const hal::SensorFrame& sensors, hal::HalStatus hal_status, bool overrun,
             std::int64_t now_ns, hal::OutputFrame& outputs, StateSample& state) noexcept;

  /// The supervisor's view after the last cycle (latency fields left to the executive).
  [[nodiscard]] const StatusSnapshot& status() const noexcept;

  [[nodiscard]] std::size_t actuatorCount() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace skillsynth::rt
