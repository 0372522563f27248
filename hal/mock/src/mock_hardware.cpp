#include "skillsynth/hal/mock/mock_hardware.hpp"

#include <algorithm>
#include <stdexcept>

#include "skillsynth/base/device_codes.hpp"
#include "skillsynth/base/monotonic_clock.hpp"
#include "skillsynth/hal/conversions.hpp"

namespace skillsynth::hal::mock {
namespace {

constexpr auto kOrder = std::memory_order_relaxed;

using base::adcTopCode;
using base::counterMask;
using base::monotonicNs;

// Spins rather than sleeps: the point is a cycle that overruns on the CPU, as
// a slow device or a preempted driver would make it.
void busyWaitNs(std::int64_t delay_ns) noexcept {
  const std::int64_t until = monotonicNs() + delay_ns;
  while (monotonicNs() < until) {
  }
}

}  // namespace

MockHardware::MockHardware(const RobotConfig& config, const MockOptions& options)
    : noise_(options.seed) {
  count_ = config.actuators.size();
  if (count_ == 0 || count_ > kMaxJoints) {
    throw std::invalid_argument("MockHardware: actuators: need 1.." + std::to_string(kMaxJoints) +
                                ", got " + std::to_string(count_));
  }
  if (config.period_ns <= 0) {
    throw std::invalid_argument("MockHardware: period_ns: must be > 0");
  }
  if (options.substeps == 0) {
    throw std::invalid_argument("MockHardware: MockOptions::substeps: must be >= 1");
  }
  period_ns_ = config.period_ns;
  substeps_ = options.substeps;
  substep_s_ = static_cast<double>(period_ns_) * 1e-9 / static_cast<double>(substeps_);
  stamp_offset_ns_ = options.stamp_offset_ns;

  for (std::size_t i = 0; i < count_; ++i) {
    const ActuatorConfig& act = config.actuators[i];
    encoders_[i] = act.encoder;
    adcs_[i] = act.adc;
    counter_masks_[i] = counterMask(act.encoder.counter_bits);
    adc_top_codes_[i] = adcTopCode(act.adc.bits);
    adc_noise_a_[i] = act.plant.adc_noise_a;
    outputs_config_[i] = act.output;
    safe_output_[i] = std::min(std::max(options.safe_output[i], act.output.min), act.output.max);
    plants_[i].configure(plantParamsFromConfig(config, i, options.hard_stops),
                         static_cast<double>(period_ns_) * 1e-9, substeps_,
                         options.initial_position_rad[i], options.initial_velocity_rad_s[i]);
    power_up_counts_[i] =
        static_cast<std::uint32_t>(static_cast<std::uint64_t>(options.encoder_offset_counts[i]));
    stop_min_rad_[i] = plants_[i].params().stop_min_rad;
    stop_max_rad_[i] = plants_[i].params().stop_max_rad;
    last_counts_[i] =
        (countsFromJointRad(encoders_[i], plants_[i].positionRad()) + power_up_counts_[i]) &
        counter_masks_[i];
  }
  referenced_at_start_ = options.referenced_at_start;

  // Kinematic joints: config.joints when given, else the actuators followed by
  // the coupled joints.
  const auto actuator_index = [&config](std::string_view name) -> std::ptrdiff_t {
    for (std::size_t i = 0; i < config.actuators.size(); ++i) {
      if (config.actuators[i].name == name) {
        return static_cast<std::ptrdiff_t>(i);
      }
    }
    return -1;
  };
  std::vector<std::string> names = config.joints;
  if (names.empty()) {
    for (const ActuatorConfig& act : config.actuators) {
      names.push_back(act.name);
    }
    for (const CouplingConfig& c : config.couplings) {
      names.push_back(c.joint);
    }
  }
  if (names.size() > kMaxJoints) {
    throw std::invalid_argument("MockHardware: joints: more than " + std::to_string(kMaxJoints));
  }
  for (std::size_t j = 0; j < names.size(); ++j) {
    const std::ptrdiff_t direct = actuator_index(names[j]);
    if (direct >= 0) {
      kinematic_actuator_[j] = static_cast<std::size_t>(direct);
      kinematic_ratio_[j] = 1.0;
      continue;
    }
    const auto coupling =
        std::find_if(config.couplings.begin(), config.couplings.end(),
                     [&](const CouplingConfig& c) { return c.joint == names[j]; });
    if (coupling == config.couplings.end()) {
      throw std::invalid_argument("MockHardware: joints[" + std::to_string(j) + "] (" + names[j] +
                                  "): neither an actuator nor a coupled joint");
    }
    const std::ptrdiff_t followed = actuator_index(coupling->actuator);
    if (followed < 0) {
      throw std::invalid_argument("MockHardware: couplings (" + coupling->joint +
                                  ").actuator: no actuator named '" + coupling->actuator + "'");
    }
    kinematic_actuator_[j] = static_cast<std::size_t>(followed);
    kinematic_ratio_[j] = coupling->ratio;
  }
  kinematic_count_ = names.size();
  kinematic_names_ = std::move(names);
  publishTruth();
}

std::size_t MockHardware::actuatorCount() const noexcept {
  return count_;
}

double MockHardware::safeOutput(std::size_t actuator) const noexcept {
  return actuator < count_ ? safe_output_[actuator] : 0.0;
}

bool MockHardware::referencedAtStart(std::size_t actuator) const noexcept {
  return actuator < count_ && referenced_at_start_;
}

void MockHardware::applyStopFaults() noexcept {
  // Jam: stops 0.1 mrad either side of where the joint is when it seizes.
  constexpr double kJamGapRad = 1e-4;
  constexpr double kNoStopRad = 1e9;
  for (std::size_t i = 0; i < count_; ++i) {
    const std::uint8_t want = faults_.jammedFromRt(i) ? 1 : (faults_.stopsMissingFromRt(i) ? 2 : 0);
    if (want == stop_fault_[i]) {
      continue;
    }
    stop_fault_[i] = want;
    const double q = plants_[i].positionRad();
    if (want == 1) {
      plants_[i].setStops(q - kJamGapRad, q + kJamGapRad);
    } else if (want == 2) {
      plants_[i].setStops(-kNoStopRad, kNoStopRad);
    } else {
      plants_[i].setStops(stop_min_rad_[i], stop_max_rad_[i]);
    }
  }
}

void MockHardware::applyOutputs(const OutputFrame* frame) noexcept {
  for (std::size_t i = 0; i < count_; ++i) {
    const double out =
        frame != nullptr
            ? std::min(std::max(frame->output[i], outputs_config_[i].min), outputs_config_[i].max)
            : safe_output_[i];
    plants_[i].setDrive(out, !faults_.actuatorDeadFromRt(i));
    published_output_[i].store(out, kTruthOrder);
  }
}

void MockHardware::start() {
  applyOutputs(nullptr);
  publishTruth();
  started_.store(true, std::memory_order_release);
}

void MockHardware::stop() noexcept {
  started_.store(false, std::memory_order_release);
  applyOutputs(nullptr);
  publishTruth();
}

std::uint32_t MockHardware::encoderCounts(std::size_t i) noexcept {
  if (faults_.encoderStuckFromRt(i)) {
    return last_counts_[i];
  }
  const std::uint32_t counts =
      countsFromJointRad(encoders_[i], plants_[i].positionRad()) + power_up_counts_[i];
  // The jump offset wraps with the counter, as a real counter's would.
  const auto offset =
      static_cast<std::uint32_t>(static_cast<std::uint64_t>(faults_.encoderOffsetCountsFromRt(i)));
  last_counts_[i] = (counts + offset) & counter_masks_[i];
  return last_counts_[i];
}

std::int32_t MockHardware::adcCode(std::size_t i) noexcept {
  // Draw the noise even when the code is pinned, so a fault on one channel
  // does not change the noise every other channel sees.
  const double measured_a =
      plants_[i].currentA() + faults_.currentOffsetAFromRt(i) + noise_.next(adc_noise_a_[i]);
  if (faults_.adcSaturatedFromRt(i)) {
    return adc_top_codes_[i];
  }
  return adcCodeFromCurrent(adcs_[i], measured_a);
}

HalStatus MockHardware::readFromRt(SensorFrame& frame) noexcept {
  if (!started_.load(std::memory_order_acquire)) {
    return HalStatus::kNotStarted;
  }
  const std::int64_t late_ns = faults_.takeLateCycleNsFromRt();
  if (late_ns > 0) {
    busyWaitNs(late_ns);
  }
  const HalStatus failed = faults_.takeReadErrorFromRt();
  if (failed != HalStatus::kOk) {
    return failed;  // the frame is left as it was: a failed read delivers nothing
  }
  frame.stamp_ns = static_cast<std::uint64_t>(sim_time_ns_) + stamp_offset_ns_;
  frame.actuator_count = count_;
  for (std::size_t i = 0; i < count_; ++i) {
    if (faults_.takeLostFrameFromRt(i)) {
      // Nothing arrived: the values are the last ones, as a backend that
      // keeps its receive buffer would show them.
      frame.encoder_counts[i] = last_counts_[i];
      frame.adc_codes[i] = last_adc_codes_[i];
      frame.status[i] = ActuatorStatus::kNoData;
      continue;
    }
    frame.encoder_counts[i] = encoderCounts(i);
    frame.adc_codes[i] = adcCode(i);
    last_adc_codes_[i] = frame.adc_codes[i];
    if (faults_.deviceErrorFromRt(i)) {
      frame.status[i] = ActuatorStatus::kDeviceError;
    } else if (isAdcSaturated(adcs_[i], frame.adc_codes[i])) {
      frame.status[i] = ActuatorStatus::kSaturated;
    } else {
      frame.status[i] = ActuatorStatus::kOk;
    }
  }
  return HalStatus::kOk;
}

HalStatus MockHardware::writeFromRt(const OutputFrame& frame) noexcept {
  if (!started_.load(std::memory_order_acquire)) {
    return HalStatus::kNotStarted;
  }
  const bool valid = frame.actuator_count == count_;
  applyStopFaults();
  applyOutputs(valid ? &frame : nullptr);
  for (std::size_t i = 0; i < count_; ++i) {
    plants_[i].advancePeriod();
  }
  sim_time_ns_ += period_ns_;
  writes_.fetch_add(1, kTruthOrder);
  publishTruth();
  const bool write_failed = faults_.takeWriteErrorFromRt();
  return valid && !write_failed ? HalStatus::kOk : HalStatus::kDeviceError;
}

void MockHardware::publishTruth() noexcept {
  for (std::size_t i = 0; i < count_; ++i) {
    published_position_rad_[i].store(plants_[i].positionRad(), kOrder);
    published_velocity_rad_s_[i].store(plants_[i].velocityRadS(), kOrder);
    published_current_a_[i].store(plants_[i].currentA(), kOrder);
  }
  published_time_ns_.store(sim_time_ns_, kOrder);
}

std::int64_t MockHardware::simTimeNs() const noexcept {
  return published_time_ns_.load(kOrder);
}

double MockHardware::truePositionRad(std::size_t actuator) const noexcept {
  return actuator < count_ ? published_position_rad_[actuator].load(kOrder) : 0.0;
}

double MockHardware::trueVelocityRadS(std::size_t actuator) const noexcept {
  return actuator < count_ ? published_velocity_rad_s_[actuator].load(kOrder) : 0.0;
}

double MockHardware::trueCurrentA(std::size_t actuator) const noexcept {
  return actuator < count_ ? published_current_a_[actuator].load(kOrder) : 0.0;
}

double MockHardware::appliedOutput(std::size_t actuator) const noexcept {
  return actuator < count_ ? published_output_[actuator].load(kTruthOrder) : 0.0;
}

double MockHardware::trueKinematicPositionRad(std::size_t joint) const noexcept {
  if (joint >= kinematic_count_) {
    return 0.0;
  }
  return kinematic_ratio_[joint] * truePositionRad(kinematic_actuator_[joint]);
}

std::size_t MockHardware::kinematicJointIndex(std::string_view name) const {
  const auto it = std::find(kinematic_names_.begin(), kinematic_names_.end(), name);
  if (it == kinematic_names_.end()) {
    throw std::out_of_range("MockHardware: no kinematic joint named '" + std::string{name} + "'");
  }
  return static_cast<std::size_t>(it - kinematic_names_.begin());
}

const ActuatorPlantParams& MockHardware::plantParams(std::size_t actuator) const noexcept {
  return plants_[std::min(actuator, count_ - 1)].params();
}

}  // namespace skillsynth::hal::mock
