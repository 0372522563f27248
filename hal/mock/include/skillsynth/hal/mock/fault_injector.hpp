#pragma once
// Faults of the bench plant, set from any non-RT thread while the loop runs and
// read by the RT thread: plain atomics, no locks, nothing allocated.

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "skillsynth/hal/cyclic_io.hpp"
#include "skillsynth/hal/joint_types.hpp"

namespace skillsynth::hal::mock {

/// Pending and active faults per actuator. Setters may be called from any
/// thread; the `...FromRt` queries from the one thread that runs the loop.
/// Indices at or beyond kMaxJoints are ignored.
class FaultInjector {
 public:
  FaultInjector() noexcept;

  /// The encoder counter freezes at its last reported value.
  void injectStuckEncoder(std::size_t actuator) noexcept;
  /// Adds `counts` to the counter once; the offset persists (a lost-count
  /// glitch). Repeated calls accumulate.
  void injectEncoderJump(std::size_t actuator, std::int64_t counts) noexcept;
  /// The current A/D code is pinned to the converter's top code.
  void injectAdcSaturation(std::size_t actuator) noexcept;
  /// The amplifier ignores its output: open circuit, no current, no torque.
  void injectDeadActuator(std::size_t actuator) noexcept;
  /// The next read busy-waits `delay_ns` of CLOCK_MONOTONIC before sampling.
  void injectLateCycle(std::int64_t delay_ns) noexcept;
  /// The next `frames` reads deliver nothing from this actuator
  /// (ActuatorStatus::kNoData, stale values), as a lost bus frame would.
  void injectLostFrames(std::size_t actuator, std::uint32_t frames) noexcept;
  /// The actuator's device reports an error (ActuatorStatus::kDeviceError)
  /// until clearFaults().
  void injectDeviceError(std::size_t actuator) noexcept;
  /// The next `reads` reads fail as a whole with `status`.
  void injectReadError(HalStatus status, std::uint32_t reads) noexcept;
  /// The next `writes` writes fail with kDeviceError (the outputs still apply).
  void injectWriteError(std::uint32_t writes) noexcept;
  /// The measured current reads `current_a` more than the winding carries
  /// (a shorted winding or a failing sensor path), until clearFaults().
  void injectCurrentOffset(std::size_t actuator, double current_a) noexcept;
  /// The joint seizes where it is (a jammed gear, a finger caught): it
  /// meets a stop right beside it either way, until clearFaults().
  void injectJam(std::size_t actuator) noexcept;
  /// The joint's hard stops are gone (a broken stop, a slipped tendon):
  /// nothing stops it, until clearFaults().
  void injectMissingStops(std::size_t actuator) noexcept;
  /// Back to a healthy plant. The encoder offset goes too, so a jumped counter
  /// reads the true angle again (the decoder sees a jump back).
  void clearFaults() noexcept;

  [[nodiscard]] bool encoderStuckFromRt(std::size_t actuator) const noexcept;
  [[nodiscard]] std::int64_t encoderOffsetCountsFromRt(std::size_t actuator) const noexcept;
  [[nodiscard]] bool adcSaturatedFromRt(std::size_t actuator) const noexcept;
  [[nodiscard]] bool actuatorDeadFromRt(std::size_t actuator) const noexcept;
  /// Returns the pending late-cycle delay and clears it (one cycle only).
  [[nodiscard]] std::int64_t takeLateCycleNsFromRt() noexcept;
  /// Pending late-cycle delay without taking it, ns (0 = none).
  [[nodiscard]] std::int64_t pendingLateCycleNs() const noexcept;
  /// True when this read of `actuator` is a lost frame (counts one down).
  [[nodiscard]] bool takeLostFrameFromRt(std::size_t actuator) noexcept;
  [[nodiscard]] bool deviceErrorFromRt(std::size_t actuator) const noexcept;
  /// kOk, or the status this read fails with (counts one down).
  [[nodiscard]] HalStatus takeReadErrorFromRt() noexcept;
  /// True when this write fails (counts one down).
  [[nodiscard]] bool takeWriteErrorFromRt() noexcept;
  [[nodiscard]] double currentOffsetAFromRt(std::size_t actuator) const noexcept;
  [[nodiscard]] bool jammedFromRt(std::size_t actuator) const noexcept;
  [[nodiscard]] bool stopsMissingFromRt(std::size_t actuator) const noexcept;

 private:
  PerJoint<std::atomic<bool>> stuck_encoder_;
  PerJoint<std::atomic<std::int64_t>> encoder_offset_counts_;
  PerJoint<std::atomic<bool>> adc_saturated_;
  PerJoint<std::atomic<bool>> dead_actuator_;
  std::atomic<std::int64_t> late_cycle_ns_{0};
  PerJoint<std::atomic<std::uint32_t>> lost_frames_;
  PerJoint<std::atomic<bool>> device_error_;
  PerJoint<std::atomic<double>> current_offset_a_;
  PerJoint<std::atomic<bool>> jammed_;
  PerJoint<std::atomic<bool>> stops_missing_;
  std::atomic<std::uint32_t> read_errors_{0};
  std::atomic<HalStatus> read_error_status_{HalStatus::kOk};
  std::atomic<std::uint32_t> write_errors_{0};
};

}  // namespace skillsynth::hal::mock
