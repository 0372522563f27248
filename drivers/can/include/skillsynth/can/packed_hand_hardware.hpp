#pragma once
// HardwareInterface over a hand that packs four joints per CAN frame
// (packed_frames.hpp, the `can.packed` section): per cycle, readFromRt drains
// the bus once and decodes the position (and, when configured, current)
// feedback frames; writeFromRt sends the command frames, outputs scaled to
// int16 by command_scale. A feedback frame missing for
// feedback_timeout_cycles or a bus-off is a HAL fault naming the frame's
// joints; from then on the backend sends zero commands until start().
//
// Raw units: positions arrive as int16 at position_scale_rad per LSB and are
// presented as the encoder counter value of that angle (hal/conversions.hpp),
// currents as the A/D code of current_scale_a * LSB (0 A when the layout has
// no current frames). Stamps: the cycle grid, like the CiA 402 backend.

#include <array>
#include <cstdint>
#include <string>

#include "skillsynth/can/can_bus.hpp"
#include "skillsynth/can/can_config.hpp"
#include "skillsynth/can/drive_status.hpp"
#include "skillsynth/hal/hardware_interface.hpp"
#include "skillsynth/hal/joint_types.hpp"
#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::can {

class PackedHandHardware final : public hal::HardwareInterface {
 public:
  /// `bus` is the endpoint of config.buses[config.packed.bus_index]. Non-RT.
  PackedHandHardware(const hal::RobotConfig& robot, const CanConfig& config, CanBus& bus);

  [[nodiscard]] std::size_t actuatorCount() const noexcept override { return count_; }
  /// Sends zero commands until every feedback frame has answered (timeout:
  /// `start_timeout_s`); throws naming the frames (and joints) that did not.
  void start() override;
  void stop() noexcept override;
  [[nodiscard]] hal::HalStatus readFromRt(hal::SensorFrame& frame) noexcept override;
  [[nodiscard]] hal::HalStatus writeFromRt(const hal::OutputFrame& frame) noexcept override;

  /// Consecutive cycles frame `k`'s feedback has been missing.
  [[nodiscard]] std::uint32_t missingCycles(std::size_t frame) const noexcept {
    return missing_[frame];
  }
  /// The first fault, or kNone; `faultedFrame()` says which feedback frame.
  [[nodiscard]] DriveFault fault() const noexcept { return fault_; }
  [[nodiscard]] int faultedFrame() const noexcept { return faulted_frame_; }
  /// "feedback frame 0x312 (index_mid, middle_abd, ...): feedback timeout" — non-RT.
  [[nodiscard]] std::string faultReport() const;

  double start_timeout_s = 0.5;

 private:
  static constexpr std::size_t kMaxFrames = (hal::kMaxJoints + 3) / 4;
  void drain() noexcept;
  [[nodiscard]] hal::HalStatus sendCommands(const hal::OutputFrame* outputs) noexcept;

  std::size_t count_ = 0;
  std::size_t frames_ = 0;
  PackedHandConfig layout_;
  CanBus* bus_;
  hal::RobotConfig robot_;  // names and conversion sections (copied at construction)
  std::array<hal::EncoderConfig, hal::kMaxJoints> encoders_{};
  std::array<hal::AdcConfig, hal::kMaxJoints> adcs_{};
  hal::PerJoint<std::uint32_t> counts_{};
  hal::PerJoint<std::int32_t> codes_{};
  std::array<bool, kMaxFrames> fresh_{};
  std::array<std::uint32_t, kMaxFrames> missing_{};
  std::int64_t period_ns_ = 0;
  std::int64_t stamp_origin_ns_ = 0;
  std::uint64_t cycles_ = 0;
  bool bus_off_ = false;
  bool send_failed_ = false;
  bool started_ = false;
  DriveFault fault_ = DriveFault::kNone;
  int faulted_frame_ = -1;
};

}  // namespace skillsynth::can
