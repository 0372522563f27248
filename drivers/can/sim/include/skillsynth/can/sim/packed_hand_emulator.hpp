#pragma once
// A hand that packs four joints per frame (the `can.packed` layout), on the
// bench plant: it latches the command frames, and when the last frame of a
// cycle's burst arrives it advances the plant one period and answers with the
// feedback frames (positions, and currents when the layout has them).
// Fault injection: drop one feedback frame, go bus-off. One thread.

#include <array>
#include <cstdint>
#include <functional>
#include <memory>

#include "skillsynth/can/can_bus.hpp"
#include "skillsynth/can/can_config.hpp"
#include "skillsynth/hal/joint_types.hpp"
#include "skillsynth/hal/mock/mock_hardware.hpp"
#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::can::sim {

class PackedHandEmulator {
 public:
  PackedHandEmulator(const hal::RobotConfig& robot, const CanConfig& config, CanBus& bus);

  void onFrame(const CanFrame& frame) noexcept;
  void poll() noexcept;

  void dropFeedback(std::size_t frame, bool on) noexcept { drop_[frame] = on; }
  void injectBusOff(const std::function<void()>& hook) noexcept;

  [[nodiscard]] hal::mock::MockHardware& plant() noexcept { return *plant_; }
  [[nodiscard]] std::uint64_t cycles() const noexcept { return cycles_; }

 private:
  static constexpr std::size_t kMaxFrames = (hal::kMaxJoints + 3) / 4;
  void answer() noexcept;

  std::size_t count_ = 0;
  std::size_t frames_ = 0;
  PackedHandConfig layout_;
  CanBus* bus_;
  std::unique_ptr<hal::mock::MockHardware> plant_;
  std::array<hal::EncoderConfig, hal::kMaxJoints> encoders_{};
  std::array<hal::AdcConfig, hal::kMaxJoints> adcs_{};
  hal::OutputFrame outputs_{};
  hal::SensorFrame sensors_{};
  std::array<bool, kMaxFrames> drop_{};
  bool silent_ = false;
  std::uint64_t cycles_ = 0;
};

}  // namespace skillsynth::can::sim
