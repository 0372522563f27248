#pragma once
// The cyclic half of the hardware contract: what the RT loop calls once per
// cycle, on the RT thread. The start-up/shutdown half (open, enable drives,
// quick stop, brakes, close) is hal/device_control.hpp; a backend implements
// both (hal/hardware_interface.hpp), the loop sees only this one.
//
// Frames carry raw device units (counter values, A/D codes, DAC volts or
// drive units); hal/conversions.hpp turns them into SI.
//
// Contract for every backend (the mock, the Comedi boards, the CAN drives):
//  - readFromRt/writeFromRt are bounded and non-blocking, noexcept, and never
//    allocate, lock or log.
//  - readFromRt fills one status per actuator, every call, so the loop can
//    tell which actuator lost its data and name it in a fault. The call's own
//    HalStatus says whether the frame is usable at all.
//  - safeOutput(i) is what the loop writes to actuator i whenever it does not
//    control it (INIT, DISABLED, FAULT, ESTOP, and the last cycle before
//    stop). Zero unless the backend says otherwise.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "skillsynth/hal/joint_types.hpp"

namespace skillsynth::hal {

/// Result of one cyclic call as a whole. Never an exception on the RT path.
enum class HalStatus : std::uint8_t {
  kOk = 0,       ///< the call worked; per-actuator status says what each gave
  kTimeout,      ///< nothing arrived within the cycle: every actuator is kNoData
  kDeviceError,  ///< the bus or board failed (bus off, board fault): nothing usable
  kNotStarted,   ///< read/write before start() or after stop()
};

/// What one actuator delivered in one read.
enum class ActuatorStatus : std::uint8_t {
  kOk = 0,           ///< fresh encoder and current values of this cycle
  kNoData = 1,       ///< lost frame: nothing arrived this cycle; the values are stale
  kDeviceError = 2,  ///< the device reports an error (drive fault, channel error)
  kSaturated = 3,    ///< fresh values, but the current measurement is at its range end
};

[[nodiscard]] constexpr std::string_view toString(ActuatorStatus s) noexcept {
  switch (s) {
    case ActuatorStatus::kOk:
      return "ok";
    case ActuatorStatus::kNoData:
      return "no_data";
    case ActuatorStatus::kDeviceError:
      return "device_error";
    case ActuatorStatus::kSaturated:
      return "saturated";
  }
  return "unknown";
}

/// One cycle's raw inputs, per actuator.
struct SensorFrame {
  std::uint64_t stamp_ns = 0;      ///< when the inputs were sampled (0: the backend has no stamp)
  std::size_t actuator_count = 0;  ///< number of valid entries
  PerJoint<std::uint32_t> encoder_counts{};  ///< raw counter value; wraps at the counter's bits
  PerJoint<std::int32_t> adc_codes{};        ///< raw A/D code of the motor current
  PerJoint<ActuatorStatus> status{};         ///< what each actuator delivered this read
};

/// One cycle's raw outputs, per actuator: DAC volts (Gifu) or drive units
/// (CiA 402 target torque, per mille of rated). Already saturated.
struct OutputFrame {
  std::size_t actuator_count = 0;
  PerJoint<double> output{};
};

/// Cyclic I/O of one robot, called from the RT thread only.
class CyclicIo {
 public:
  virtual ~CyclicIo() = default;

  /// Number of actuators the backend drives (== config actuators). Any thread.
  [[nodiscard]] virtual std::size_t actuatorCount() const noexcept = 0;

  /// Output (device units) that leaves actuator `actuator` safe: no torque,
  /// or whatever value the device needs to hold still. Constant after
  /// construction; any thread. Default: 0 for every actuator.
  [[nodiscard]] virtual double safeOutput(std::size_t actuator) const noexcept {
    (void)actuator;
    return 0.0;
  }

  /// True when actuator `actuator`'s counter reads the joint angle from the
  /// first read on (an absolute encoder, a drive homed before, a bench plant
  /// told so), so the loop need not home it. Constant after construction;
  /// any thread. Default: false (an incremental counter).
  [[nodiscard]] virtual bool referencedAtStart(std::size_t actuator) const noexcept {
    (void)actuator;
    return false;
  }

  /// RT. Samples every input of this cycle into `frame`, including
  /// frame.status for every actuator.
  [[nodiscard]] virtual HalStatus readFromRt(SensorFrame& frame) noexcept = 0;
  /// RT. Sends this cycle's outputs.
  [[nodiscard]] virtual HalStatus writeFromRt(const OutputFrame& frame) noexcept = 0;
};

}  // namespace skillsynth::hal
