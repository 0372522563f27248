#include "skillsynth/can/packed_hand_hardware.hpp"

#include <cstdio>
#include <stdexcept>

#include "skillsynth/base/monotonic_clock.hpp"
#include "skillsynth/can/bus_error.hpp"
#include "skillsynth/can/packed_frames.hpp"
#include "skillsynth/hal/conversions.hpp"

namespace skillsynth::can {
namespace {

using base::monotonicNs;

std::string hexId(std::uint32_t id) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "0x%03X", id);
  return buf;
}

}  // namespace

PackedHandHardware::PackedHandHardware(const hal::RobotConfig& robot, const CanConfig& config,
                                       CanBus& bus)
    : count_(robot.actuators.size()),
      frames_((robot.actuators.size() + 3) / 4),
      layout_(config.packed),
      bus_(&bus),
      robot_(robot),
      period_ns_(robot.period_ns) {
  if (!config.has_packed) {
    throw std::invalid_argument(robot.source_file + ": can: no packed section");
  }
  if (count_ > hal::kMaxJoints) {
    throw std::invalid_argument("PackedHandHardware: more actuators than kMaxJoints");
  }
  for (std::size_t i = 0; i < count_; ++i) {
    encoders_[i] = robot.actuators[i].encoder;
    adcs_[i] = robot.actuators[i].adc;
    counts_[i] = hal::countsFromJointRad(encoders_[i], 0.0);
    codes_[i] = hal::adcCodeFromCurrent(adcs_[i], 0.0);
  }
}

void PackedHandHardware::drain() noexcept {
  CanFrame f;
  for (int n = 0; n < 1024 && bus_->tryReceive(f) == CanIoStatus::kOk; ++n) {
    if (f.isError()) {
      bus_off_ = bus_off_ || decodeBusError(f).bus_off;
      continue;
    }
    if (const std::optional<std::size_t> k =
            packedFrameIndex(f, layout_.feedback_base_id, frames_)) {
      const PackedValues v = *decodePacked(f, f.id);
      for (std::size_t j = 0; j < kJointsPerPackedFrame; ++j) {
        const std::size_t i = 4 * *k + j;
        if (i < count_) {
          counts_[i] = hal::countsFromJointRad(encoders_[i],
                                               fromPackedLsb(v[j], layout_.position_scale_rad));
        }
      }
      fresh_[*k] = true;
      continue;
    }
    if (layout_.current_base_id != 0) {
      if (const std::optional<std::size_t> k =
              packedFrameIndex(f, layout_.current_base_id, frames_)) {
        const PackedValues v = *decodePacked(f, f.id);
        for (std::size_t j = 0; j < kJointsPerPackedFrame; ++j) {
          const std::size_t i = 4 * *k + j;
          if (i < count_) {
            codes_[i] =
                hal::adcCodeFromCurrent(adcs_[i], fromPackedLsb(v[j], layout_.current_scale_a));
          }
        }
      }
    }
  }
}

hal::HalStatus PackedHandHardware::readFromRt(hal::SensorFrame& frame) noexcept {
  if (!started_) {
    return hal::HalStatus::kNotStarted;
  }
  drain();
  // Per actuator (hal/cyclic_io.hpp): a feedback frame that did not come
  // is a lost frame of its four joints; a frame missing for
  // feedback_timeout_cycles is a device error of its joints (the backend
  // then sends zero to the whole hand). Bus-off or a failed send fail the
  // whole read: every joint shares the one bus.
  for (std::size_t k = 0; k < frames_; ++k) {
    if (fresh_[k]) {
      missing_[k] = 0;
    } else if (++missing_[k] >= layout_.feedback_timeout_cycles && fault_ == DriveFault::kNone) {
      fault_ = DriveFault::kFeedbackTimeout;
      faulted_frame_ = static_cast<int>(k);
    }
  }
  if (bus_off_ && fault_ == DriveFault::kNone) {
    fault_ = DriveFault::kBusOff;
  }
  if (send_failed_ && fault_ == DriveFault::kNone) {
    fault_ = DriveFault::kSendFailed;
  }
  frame.actuator_count = count_;
  for (std::size_t i = 0; i < count_; ++i) {
    const std::size_t k = i / kJointsPerPackedFrame;
    frame.encoder_counts[i] = counts_[i];
    frame.adc_codes[i] = codes_[i];
    frame.status[i] = missing_[k] >= layout_.feedback_timeout_cycles
                          ? hal::ActuatorStatus::kDeviceError
                      : fresh_[k] ? hal::ActuatorStatus::kOk
                                  : hal::ActuatorStatus::kNoData;
  }
  fresh_.fill(false);  // the next read wants the next cycle's frames
  frame.stamp_ns = static_cast<std::uint64_t>(stamp_origin_ns_ +
                                              static_cast<std::int64_t>(cycles_) * period_ns_);
  if (fault_ == DriveFault::kBusOff || fault_ == DriveFault::kSendFailed) {
    return hal::HalStatus::kDeviceError;
  }
  return hal::HalStatus::kOk;
}

hal::HalStatus PackedHandHardware::sendCommands(const hal::OutputFrame* outputs) noexcept {
  bool ok = true;
  for (std::size_t k = 0; k < frames_; ++k) {
    PackedValues v{};
    for (std::size_t j = 0; j < kJointsPerPackedFrame; ++j) {
      const std::size_t i = 4 * k + j;
      if (outputs != nullptr && i < count_ && fault_ == DriveFault::kNone) {
        v[j] = toPackedLsb(outputs->output[i], layout_.command_scale);
      }
    }
    ok = bus_->trySend(encodePacked(layout_.command_base_id + static_cast<std::uint32_t>(k), v)) ==
             CanIoStatus::kOk &&
         ok;
  }
  ++cycles_;
  return ok ? hal::HalStatus::kOk : hal::HalStatus::kDeviceError;
}

hal::HalStatus PackedHandHardware::writeFromRt(const hal::OutputFrame& frame) noexcept {
  if (!started_) {
    return hal::HalStatus::kNotStarted;
  }
  const bool valid = frame.actuator_count == count_;
  const hal::HalStatus s = sendCommands(valid ? &frame : nullptr);
  send_failed_ = send_failed_ || s != hal::HalStatus::kOk;
  return valid ? s : hal::HalStatus::kDeviceError;
}

void PackedHandHardware::start() {
  started_ = false;
  fault_ = DriveFault::kNone;
  faulted_frame_ = -1;
  bus_off_ = false;
  send_failed_ = false;
  missing_.fill(0);
  CanFrame stale;
  while (bus_->tryReceive(stale) == CanIoStatus::kOk) {
  }
  std::array<bool, kMaxFrames> seen{};
  const std::int64_t deadline = monotonicNs() + static_cast<std::int64_t>(start_timeout_s * 1e9);
  while (true) {
    fresh_.fill(false);
    if (sendCommands(nullptr) != hal::HalStatus::kOk) {
      throw std::runtime_error("CAN bus " + bus_->name() + ": zero commands refused");
    }
    (void)bus_->waitReadable(period_ns_);
    drain();
    bool all = true;
    for (std::size_t k = 0; k < frames_; ++k) {
      seen[k] = seen[k] || fresh_[k];
      all = all && seen[k];
    }
    if (all) {
      break;
    }
    if (monotonicNs() > deadline) {
      std::string missing;
      for (std::size_t k = 0; k < frames_; ++k) {
        if (!seen[k]) {
          missing += (missing.empty() ? "" : ", ") +
                     hexId(layout_.feedback_base_id + static_cast<std::uint32_t>(k));
        }
      }
      throw std::runtime_error("CAN bus " + bus_->name() + ": no packed feedback within " +
                               std::to_string(start_timeout_s) + " s on " + missing);
    }
  }
  if (bus_off_) {
    throw std::runtime_error("CAN bus " + bus_->name() + ": bus-off at start-up");
  }
  fresh_.fill(true);  // the feedback the start-up waited for is the first read's
  stamp_origin_ns_ = monotonicNs() - static_cast<std::int64_t>(cycles_) * period_ns_;
  started_ = true;
}

void PackedHandHardware::stop() noexcept {
  if (started_) {
    (void)sendCommands(nullptr);
  }
  started_ = false;
}

std::string PackedHandHardware::faultReport() const {
  if (fault_ == DriveFault::kNone) {
    return "";
  }
  if (faulted_frame_ < 0) {
    return std::string("bus ") + bus_->name() + ": " + toString(fault_);
  }
  const auto k = static_cast<std::size_t>(faulted_frame_);
  std::string joints;
  for (std::size_t i = 4 * k; i < std::min(count_, 4 * k + 4); ++i) {
    joints += (joints.empty() ? "" : ", ") + robot_.actuators[i].name;
  }
  return "feedback frame " + hexId(layout_.feedback_base_id + static_cast<std::uint32_t>(k)) +
         " (" + joints + "): " + toString(fault_) + " (" + std::to_string(missing_[k]) + " cycles)";
}

}  // namespace skillsynth::can
