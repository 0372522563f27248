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

void FaultInjector::clearFaults() noexcept {
  for (std::size_t i = 0; i < kMaxJoints; ++i) {
    stuck_encoder_[i].store(false, kOrder);
    encoder_offset_counts_[i].store(0, kOrder);
    adc_saturated_[i].store(false, kOrder);
    dead_actuator_[i].store(false, kOrder);
  }
  late_cycle_ns_.store(0, kOrder);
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
