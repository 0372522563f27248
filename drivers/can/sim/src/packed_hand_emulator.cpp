#include "skillsynth/can/sim/packed_hand_emulator.hpp"

#include <stdexcept>

#include "skillsynth/can/packed_frames.hpp"
#include "skillsynth/hal/conversions.hpp"

namespace skillsynth::can::sim {

PackedHandEmulator::PackedHandEmulator(const hal::RobotConfig& robot, const CanConfig& config,
                                       CanBus& bus)
    : count_(robot.actuators.size()),
      frames_((robot.actuators.size() + 3) / 4),
      layout_(config.packed),
      bus_(&bus) {
  if (!config.has_packed) {
    throw std::invalid_argument(robot.source_file + ": can: no packed section to emulate");
  }
  for (std::size_t i = 0; i < count_; ++i) {
    encoders_[i] = robot.actuators[i].encoder;
    adcs_[i] = robot.actuators[i].adc;
  }
  plant_ = std::make_unique<hal::mock::MockHardware>(robot, hal::mock::MockOptions{});
  plant_->start();
  outputs_.actuator_count = count_;
  (void)plant_->readFromRt(sensors_);
}

void PackedHandEmulator::onFrame(const CanFrame& frame) noexcept {
  if (silent_) {
    return;
  }
  const std::optional<std::size_t> k = packedFrameIndex(frame, layout_.command_base_id, frames_);
  if (!k) {
    return;
  }
  const PackedValues v = *decodePacked(frame, frame.id);
  for (std::size_t j = 0; j < kJointsPerPackedFrame; ++j) {
    const std::size_t i = 4 * *k + j;
    if (i < count_) {
      outputs_.output[i] = fromPackedLsb(v[j], layout_.command_scale);
    }
  }
  if (*k + 1 == frames_) {
    answer();
  }
}

void PackedHandEmulator::answer() noexcept {
  ++cycles_;
  (void)plant_->writeFromRt(outputs_);
  (void)plant_->readFromRt(sensors_);
  for (std::size_t k = 0; k < frames_; ++k) {
    if (drop_[k]) {
      continue;
    }
    PackedValues pos{};
    PackedValues cur{};
    for (std::size_t j = 0; j < kJointsPerPackedFrame; ++j) {
      const std::size_t i = 4 * k + j;
      if (i >= count_) {
        continue;
      }
      // The hand reports its joint angle: the plant's counter decoded
      // against the power-on reference (a freshly reset decoder, signed).
      hal::EncoderDecoder decoder(encoders_[i]);
      decoder.reset(sensors_.encoder_counts[i]);
      const double q = decoder.positionRad();
      pos[j] = toPackedLsb(q, layout_.position_scale_rad);
      cur[j] = toPackedLsb(hal::currentFromAdcCode(adcs_[i], sensors_.adc_codes[i]),
                           layout_.current_scale_a);
    }
    const auto id = static_cast<std::uint32_t>(k);
    (void)bus_->trySend(encodePacked(layout_.feedback_base_id + id, pos));
    if (layout_.current_base_id != 0) {
      (void)bus_->trySend(encodePacked(layout_.current_base_id + id, cur));
    }
  }
}

void PackedHandEmulator::poll() noexcept {
  CanFrame f;
  while (bus_->tryReceive(f) == CanIoStatus::kOk) {
    onFrame(f);
  }
}

void PackedHandEmulator::injectBusOff(const std::function<void()>& hook) noexcept {
  if (hook) {
    hook();
  }
  silent_ = true;
}

}  // namespace skillsynth::can::sim
