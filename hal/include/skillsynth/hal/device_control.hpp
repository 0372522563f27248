#pragma once
// The configuration half of the hardware contract: bringing devices up and
// down, apart from the cyclic I/O (hal/cyclic_io.hpp). Called from the non-RT
// set-up thread only, never while the RT loop is inside readFromRt/writeFromRt
// except where a call says so.
//
// Order at start-up:  start() -> [releaseBrakes()] -> [enableDrives()] -> loop
// Order at shutdown:  loop's last cycle writes safeOutput -> stop()
// stop() must leave the hardware safe on its own (safe outputs, drives
// disabled, brakes engaged), so that an exit path that only reaches stop()
// is still safe.

#include "skillsynth/hal/cyclic_io.hpp"

namespace skillsynth::hal {

class DeviceControl {
 public:
  virtual ~DeviceControl() = default;

  /// Opens the devices and arms every output at its safe value. Non-RT; may
  /// throw std::runtime_error naming the device and what failed.
  virtual void start() = 0;
  /// Writes the safe outputs, disables drives, engages brakes, releases the
  /// devices. Non-RT; idempotent; never throws. Later cyclic calls return
  /// HalStatus::kNotStarted.
  virtual void stop() noexcept = 0;

  /// Power stages on (CiA 402: to Operation Enabled). Non-RT. Default: a
  /// backend without a power state machine (a DAC and an amplifier) has
  /// nothing to do.
  [[nodiscard]] virtual HalStatus enableDrives() noexcept { return HalStatus::kOk; }
  /// Power stages off. Non-RT; never fails.
  virtual void disableDrives() noexcept {}
  /// The device's own controlled stop (CiA 402 Quick Stop). May be called
  /// from any thread, including while the loop runs; never blocks.
  [[nodiscard]] virtual HalStatus quickStop() noexcept { return HalStatus::kOk; }
  /// Holding brakes. Non-RT. Default: no brakes.
  [[nodiscard]] virtual HalStatus releaseBrakes() noexcept { return HalStatus::kOk; }
  virtual void engageBrakes() noexcept {}
};

}  // namespace skillsynth::hal
