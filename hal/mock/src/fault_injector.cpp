#include "skillsynth/hal/mock/fault_injector.hpp"

namespace skillsynth::hal::mock {
namespace {

// Each flag is independent and carries no data with it, so relaxed order is
// enough: the RT thread sees the fault at the latest one cycle later.
constexpr auto kOrder = std::memory_order_relaxed;

}  // namespace

FaultInjector::FaultInjector() noexcept {
  clearFaults();
}

void FaultInjector::injectStuckEncoder(std::size_t actuator) noexcept {
  if (actuator < kMaxJoints) {
    stuck_encoder_[actuator].store(true, kOrder);
  }
}

void FaultInjector::injectEncoderJump(std::size_t actuator, std::int64_t counts) noexcept {
  if (actuator < kMaxJoints) {
    encoder_offset_counts_[actuator].fetch_add(counts, kOrder);
  }
}

void FaultInjector::injectAdcSaturation(std::size_t actuator) noexcept {
  if (actuator < kMaxJoints) {
    adc_saturated_[actuator].store(true, kOrder);
  }
}

void FaultInjector::injectDeadActuator(std::size_t actuator) noexcept {
  if (actuator < kMaxJoints) {
    dead_actuator_[actuator].store(true, kOrder);
  }
}

void FaultInjector::injectLateCycle(std::int64_t delay_ns) noexcept {
  late_cycle_ns_.store(delay_ns > 0 ? delay_ns : 0, kOrder);
}

void FaultInjector::injectLostFrames(std::size_t actuator, std::uint32_t frames) noexcept {
  if (actuator < kMaxJoints) {
    lost_frames_[actuator].store(frames, kOrder);
  }
}

void FaultInjector::injectDeviceError(std::size_t actuator) noexcept {
  if (actuator < kMaxJoints) {
    device_error_[actuator].store(true, kOrder);
  }
}

void FaultInjector::injectReadError(HalStatus status, std::uint32_t reads) noexcept {
  read_error_status_.store(status, kOrder);
  read_errors_.store(status == HalStatus::kOk ? 0 : reads, kOrder);
}

void FaultInjector::injectWriteError(std::uint32_t writes) noexcept {
  write_errors_.store(writes, kOrder);
}

void FaultInjector::injectCurrentOffset(std::size_t actuator, double current_a) noexcept {
  if (actuator < kMaxJoints) {
    current_offset_a_[actuator].store(current_a, kOrder);
  }
}

void FaultInjector::injectJam(std::size_t actuator) noexcept {
  if (actuator < kMaxJoints) {
    jammed_[actuator].store(true, kOrder);
  }
}

void FaultInjector::injectMissingStops(std::size_t actuator) noexcept {
  if (actuator < kMaxJoints) {
    stops_missing_[actuator].store(true, kOrder);
  }
}

bool FaultInjector::jammedFromRt(std::size_t actuator) const noexcept {
  return actuator < kMaxJoints && jammed_[actuator].load(kOrder);
}

bool FaultInjector::stopsMissingFromRt(std::size_t actuator) const noexcept {
  return actuator < kMaxJoints && stops_missing_[actuator].load(kOrder);
}

void FaultInjector::clearFaults() noexcept {
  for (std::size_t i = 0; i < kMaxJoints; ++i) {
    stuck_encoder_[i].store(false, kOrder);
    encoder_offset_counts_[i].store(0, kOrder);
    adc_saturated_[i].store(false, kOrder);
    dead_actuator_[i].store(false, kOrder);
    lost_frames_[i].store(0, kOrder);
    device_error_[i].store(false, kOrder);
    current_offset_a_[i].store(0.0, kOrder);
    jammed_[i].store(false, kOrder);
    stops_missing_[i].store(false, kOrder);
  }
  late_cycle_ns_.store(0, kOrder);
  read_errors_.store(0, kOrder);
  write_errors_.store(0, kOrder);
}

namespace {

// Counts a pending count down by one; true when one was pending. Only the RT
// thread decrements, so a load and a store are enough (a setter racing it
// replaces the count, which is what a new injection means).
bool takeOne(std::atomic<std::uint32_t>& pending) noexcept {
  const std::uint32_t n = pending.load(kOrder);
  if (n == 0) {
    return false;
  }
  pending.store(n - 1, kOrder);
  return true;
}

}  // namespace

bool FaultInjector::takeLostFrameFromRt(std::size_t actuator) noexcept {
  return actuator < kMaxJoints && takeOne(lost_frames_[actuator]);
}

bool FaultInjector::deviceErrorFromRt(std::size_t actuator) const noexcept {
  return actuator < kMaxJoints && device_error_[actuator].load(kOrder);
}

HalStatus FaultInjector::takeReadErrorFromRt() noexcept {
  return takeOne(read_errors_) ? read_error_status_.load(kOrder) : HalStatus::kOk;
}

bool FaultInjector::takeWriteErrorFromRt() noexcept {
  return takeOne(write_errors_);
}

double FaultInjector::currentOffsetAFromRt(std::size_t actuator) const noexcept {
  return actuator < kMaxJoints ? current_offset_a_[actuator].load(kOrder) : 0.0;
}

bool FaultInjector::encoderStuckFromRt(std::size_t actuator) const noexcept {
  return actuator < kMaxJoints && stuck_encoder_[actuator].load(kOrder);
}

std::int64_t FaultInjector::encoderOffsetCountsFromRt(std::size_t actuator) const noexcept {
  return actuator < kMaxJoints ? encoder_offset_counts_[actuator].load(kOrder) : 0;
}

bool FaultInjector::adcSaturatedFromRt(std::size_t actuator) const noexcept {
  return actuator < kMaxJoints && adc_saturated_[actuator].load(kOrder);
}

bool FaultInjector::actuatorDeadFromRt(std::size_t actuator) const noexcept {
  return actuator < kMaxJoints && dead_actuator_[actuator].load(kOrder);
}

std::int64_t FaultInjector::takeLateCycleNsFromRt() noexcept {
  // Cheap check first: the common case is no fault, and a load is lighter than
  // an exchange's read-modify-write.
  if (late_cycle_ns_.load(kOrder) == 0) {
    return 0;
  }
  return late_cycle_ns_.exchange(0, kOrder);
}

std::int64_t FaultInjector::pendingLateCycleNs() const noexcept {
  return late_cycle_ns_.load(kOrder);
}

}  // namespace skillsynth::hal::mock
