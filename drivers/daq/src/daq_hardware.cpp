#include "skillsynth/drivers/daq/daq_hardware.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "skillsynth/base/monotonic_clock.hpp"
#include "skillsynth/drivers/daq/fatal_signal_guard.hpp"

namespace skillsynth::drivers::daq {
namespace {

std::uint64_t monotonicNs() noexcept {
  return static_cast<std::uint64_t>(base::monotonicNs());
}

}  // namespace

DaqHardware::DaqHardware(const hal::RobotConfig& robot, DaqConfig config, DeviceOpener opener,
                         DaqHardwareOptions options)
    : robot_(robot),
      config_(std::move(config)),
      opener_(std::move(opener)),
      options_(options),
      count_(robot.actuators.size()) {
  if (count_ > hal::kMaxJoints) {
    throw std::invalid_argument("more actuators than hal::kMaxJoints");
  }
  const double period_s = static_cast<double>(robot.period_ns) * 1e-9;
  stuck_cycles_ =
      static_cast<std::uint32_t>(std::ceil(robot.safety.stuck_encoder_time_s / period_s));
  for (std::size_t a = 0; a < count_; ++a) {
    const hal::ActuatorConfig& act = robot.actuators[a];
    const double current_a = robot.safety.stuck_encoder_current_a > 0.0
                                 ? robot.safety.stuck_encoder_current_a
                                 : 0.5 * act.limits.current_max_a;
    stuck_v_[a] = current_a * act.output.units_per_amp;
  }
}

DaqHardware::~DaqHardware() {
  stop();
}

std::size_t DaqHardware::actuatorCount() const noexcept {
  return count_;
}

void DaqHardware::start() {
  if (started_.load()) {
    return;
  }
  try {
    devices_.clear();
    for (const DaqDeviceConfig& d : config_.devices) {
      devices_.push_back(opener_(d));
      if (!devices_.back()) {
        throw DaqStartupError(d.path + ": could not be opened");
      }
    }
    std::vector<DaqDevice*> raw;
    for (const auto& d : devices_) {
      raw.push_back(d.get());
    }
    ranges_ = checkBoards(config_, robot_, raw);
    configureBoards(config_, robot_, raw);
    for (std::size_t a = 0; a < count_; ++a) {
      safe_codes_[a] = fromPhysical(ranges_.dac[a], config_.safe_v);
      written_v_[a] = config_.safe_v;
      still_cycles_[a] = 0;
      faults_[a].store(kDaqFaultNone);
    }
    program_ = std::make_unique<CycleProgram>(config_, count_, safe_codes_);
    latched_.store(false);
    device_failed_.fill(false);
    have_last_counts_ = false;
    watchdog_level_ = false;

    // Outputs to the safe value before anything else, and prove that the
    // lists run: a board that takes the configuration but fails the cycle's
    // instructions must not get as far as the loop.
    for (std::size_t d = 0; d < program_->deviceCount(); ++d) {
      DeviceLists& lists = program_->device(d);
      const auto run_once = [&](auto& list, const char* what) {
        if (!list.empty() &&
            devices_[d]->doInsnListFromRt(list.list()) != static_cast<int>(list.size())) {
          throw DaqStartupError(devices_[d]->path() + ": the cycle's " + what +
                                " instruction list failed: " + devices_[d]->lastError());
        }
      };
      run_once(lists.safe, "write");
      run_once(lists.reads, "read");
      if (options_.guard_fatal_signals && !lists.safe.empty()) {
        (void)registerSafeOutput(*devices_[d], lists.safe.list());
      }
    }
  } catch (...) {
    closeAll();
    throw;
  }
  warnings_.clear();
  if (!config_.watchdog) {
    warnings_.emplace_back(
        "no watchdog output configured (daq.watchdog): if this process dies or hangs, the D/A "
        "converters keep their last voltage on the motors");
    std::fprintf(stderr, "skillsynth daq: warning: %s\n", warnings_.back().c_str());
  }
  started_.store(true);
}

void DaqHardware::writeSafe(std::size_t device) noexcept {
  auto& safe = program_->device(device).safe;
  if (safe.empty() ||
      devices_[device]->doInsnListFromRt(safe.list()) == static_cast<int>(safe.size())) {
    return;
  }
  // The core stopped the list at the failing instruction: the outputs after
  // it still hold their last command. Run each instruction on its own so
  // every channel that can be made safe is.
  for (std::size_t i = 0; i < safe.size(); ++i) {
    comedi_insnlist one{1, &safe.insn(i)};
    if (devices_[device]->doInsnListFromRt(one) != 1) {
      (void)devices_[device]->doInsnListFromRt(one);  // one retry: a transient error
    }
  }
}

void DaqHardware::closeAll() noexcept {
  for (const auto& d : devices_) {
    if (d) {
      unregisterSafeOutput(*d);
    }
  }
  devices_.clear();  // closes the boards
}

void DaqHardware::stop() noexcept {
  if (!started_.exchange(false)) {
    return;
  }
  for (std::size_t d = 0; d < program_->deviceCount(); ++d) {
    writeSafe(d);
  }
  closeAll();
}

void DaqHardware::latch(std::size_t a, std::uint8_t bits) noexcept {
  faults_[a].fetch_or(bits, std::memory_order_relaxed);
  latched_.store(true, std::memory_order_relaxed);
}

void DaqHardware::markDevice(std::size_t device) noexcept {
  for (std::size_t a = 0; a < count_; ++a) {
    if (program_->counterSlot(a).device == device || program_->adcSlot(a).device == device ||
        program_->dacSlot(a).device == device) {
      latch(a, kDaqFaultInstruction);
    }
  }
}

hal::HalStatus DaqHardware::readFromRt(hal::SensorFrame& frame) noexcept {
  if (!started_.load(std::memory_order_relaxed)) {
    return hal::HalStatus::kNotStarted;
  }
  frame.stamp_ns = options_.clock != nullptr ? options_.clock->nowNs() : monotonicNs();
  bool failed = false;
  for (std::size_t d = 0; d < program_->deviceCount(); ++d) {
    auto& reads = program_->device(d).reads;
    device_failed_[d] = !reads.empty() && devices_[d]->doInsnListFromRt(reads.list()) !=
                                              static_cast<int>(reads.size());
    if (device_failed_[d]) {
      markDevice(d);
      failed = true;
    }
  }
  frame.actuator_count = count_;
  for (std::size_t a = 0; a < count_; ++a) {
    const Slot c = program_->counterSlot(a);
    const Slot i = program_->adcSlot(a);
    const std::uint32_t counts = program_->device(c.device).reads.word(c.insn);
    const std::uint32_t code = program_->device(i.device).reads.word(i.insn);
    frame.encoder_counts[a] = counts;
    frame.adc_codes[a] = static_cast<std::int32_t>(code);
    if (device_failed_[c.device] || device_failed_[i.device]) {
      continue;  // the words hold last cycle's values
    }
    if (isSaturated(ranges_.adc[a], code)) {
      latch(a, kDaqFaultAdcSaturated);
    }
    const bool driven = std::fabs(written_v_[a] - config_.safe_v) > stuck_v_[a];
    if (have_last_counts_ && counts == last_counts_[a] && driven) {
      if (++still_cycles_[a] >= stuck_cycles_) {
        latch(a, kDaqFaultCounterStuck);
      }
    } else {
      still_cycles_[a] = 0;
    }
    last_counts_[a] = counts;
  }
  have_last_counts_ = true;
  // Per actuator (hal/cyclic_io.hpp), so the controller's fault names the
  // joint: a latched fault of this actuator's channels is its device error;
  // a saturated current reading alone is kSaturated (the controller's
  // adc_saturation). The whole read fails when a board's list failed.
  for (std::size_t a = 0; a < count_; ++a) {
    const std::uint8_t f = faults_[a].load(std::memory_order_relaxed);
    frame.status[a] = f == 0                       ? hal::ActuatorStatus::kOk
                      : f == kDaqFaultAdcSaturated ? hal::ActuatorStatus::kSaturated
                                                   : hal::ActuatorStatus::kDeviceError;
  }
  return failed ? hal::HalStatus::kDeviceError : hal::HalStatus::kOk;
}

hal::HalStatus DaqHardware::writeFromRt(const hal::OutputFrame& frame) noexcept {
  if (!started_.load(std::memory_order_relaxed)) {
    return hal::HalStatus::kNotStarted;
  }
  const bool bad_frame = frame.actuator_count != count_;
  const bool safe = bad_frame || latched_.load(std::memory_order_relaxed);
  for (std::size_t a = 0; a < count_; ++a) {
    const double v = safe ? config_.safe_v : frame.output[a];
    const Slot s = program_->dacSlot(a);
    program_->device(s.device).writes.word(s.insn) =
        safe ? safe_codes_[a] : fromPhysical(ranges_.dac[a], v);
    written_v_[a] = std::isnan(v) ? config_.safe_v : v;
  }
  if (program_->hasWatchdog()) {
    // The relay stays closed only while this line keeps changing, so a hung
    // loop or a latched fault drops it.
    watchdog_level_ = !watchdog_level_ && !safe;
    const Slot w = program_->watchdogSlot();
    program_->device(w.device).writes.word(w.insn, 1) =
        watchdog_level_ ? program_->watchdogMask() : 0;
  }
  bool failed = false;
  for (std::size_t d = 0; d < program_->deviceCount(); ++d) {
    auto& writes = program_->device(d).writes;
    if (!writes.empty() &&
        devices_[d]->doInsnListFromRt(writes.list()) != static_cast<int>(writes.size())) {
      markDevice(d);
      writeSafe(d);  // part of the list may have run: put every output back to safe
      failed = true;
    }
  }
  return failed || bad_frame ? hal::HalStatus::kDeviceError : hal::HalStatus::kOk;
}

std::uint8_t DaqHardware::actuatorFaults(std::size_t a) const noexcept {
  return a < count_ ? faults_[a].load(std::memory_order_relaxed) : std::uint8_t{0};
}

bool DaqHardware::safeOutputLatched() const noexcept {
  return latched_.load(std::memory_order_relaxed);
}

}  // namespace skillsynth::drivers::daq
