#pragma once
// The narrow cyclic I/O interface between the RT loop and the hardware. The
// mock plant, the Comedi boards and the CAN drives implement it; so can a gmock.
// Frames carry raw device units; hal/conversions.hpp turns them into SI.

#include <cstdint>

#include "skillsynth/hal/joint_types.hpp"

namespace skillsynth::hal {

/// Result of one cyclic I/O call. Never an exception on the RT path.
enum class HalStatus : std::uint8_t {
  kOk = 0,
  kTimeout,      ///< a device did not answer within the cycle
  kDeviceError,  ///< the device reported an error (bus off, board fault, ...)
  kNotStarted,   ///< read/write before start() or after stop()
};

/// One cycle's raw inputs, per actuator.
struct SensorFrame {
  std::uint64_t stamp_ns = 0;                ///< CLOCK_MONOTONIC when the inputs were sampled
  std::size_t actuator_count = 0;            ///< number of valid entries
  PerJoint<std::uint32_t> encoder_counts{};  ///< raw counter value; wraps at the counter's bits
  PerJoint<std::int32_t> adc_codes{};        ///< raw A/D code of the motor current
};

/// One cycle's raw outputs, per actuator: DAC volts (Gifu) or drive units
/// (CiA 402 target torque, per mille of rated). Already saturated.
struct OutputFrame {
  std::size_t actuator_count = 0;
  PerJoint<double> output{};
};

/// Cyclic I/O of one robot. `readFromRt`/`writeFromRt` are called once per
/// cycle from the RT thread: non-blocking (bounded), noexcept, no allocation.
/// `start`/`stop` are called from the non-RT set-up thread.
class HardwareInterface {
 public:
  virtual ~HardwareInterface() = default;

  /// Number of actuators the backend drives (== config actuators).
  [[nodiscard]] virtual std::size_t actuatorCount() const noexcept = 0;

  /// Opens devices, arms outputs at zero. Non-RT; may throw with context.
  virtual void start() = 0;
  /// Writes zero outputs and releases devices. Non-RT; must not throw.
  virtual void stop() noexcept = 0;

  /// Samples every input of this cycle into `frame`.
  [[nodiscard]] virtual HalStatus readFromRt(SensorFrame& frame) noexcept = 0;
  /// Sends this cycle's outputs.
  [[nodiscard]] virtual HalStatus writeFromRt(const OutputFrame& frame) noexcept = 0;
};

}  // namespace skillsynth::hal
