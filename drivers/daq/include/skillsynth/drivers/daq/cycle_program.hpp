#pragma once
// The per-cycle instruction lists of a DAQ layout, one read list and one
// write list per board (comedi runs a list on one device's file descriptor,
// so a layout spread over N boards costs N system calls each way), plus a
// third list per board that writes the safe value to every D/A channel and
// drops the watchdog line. Built once at start-up from the configuration;
// the driver fills and runs them every cycle.

#include <array>
#include <cstddef>
#include <cstdint>

#include "skillsynth/drivers/daq/daq_config.hpp"
#include "skillsynth/drivers/daq/insn_list.hpp"
#include "skillsynth/hal/joint_types.hpp"

namespace skillsynth::drivers::daq {

/// Boards one layout may use.
inline constexpr std::size_t kMaxDaqDevices = 8;
/// A counter and an A/D reading per actuator.
inline constexpr std::size_t kMaxReadInsns = 2 * hal::kMaxJoints;
/// A D/A write per actuator and the watchdog.
inline constexpr std::size_t kMaxWriteInsns = hal::kMaxJoints + 1;

/// Where one signal's sample word lives: instruction `insn` of board `device`'s list.
struct Slot {
  std::uint8_t device = 0;
  std::uint16_t insn = 0;
};

/// The lists of one board.
struct DeviceLists {
  InsnList<kMaxReadInsns> reads;
  InsnList<kMaxWriteInsns> writes;
  InsnList<kMaxWriteInsns> safe;
};

class CycleProgram {
 public:
  /// Builds the lists of `config` for `actuator_count` actuators: per board,
  /// reads in actuator order (counter, then A/D, of each), writes in actuator
  /// order then the watchdog. `safe_codes[a]` is the D/A code of the safe
  /// value on actuator a's channel. Non-RT; throws std::invalid_argument when
  /// the layout exceeds the fixed capacities.
  CycleProgram(const DaqConfig& config, std::size_t actuator_count,
               const hal::PerJoint<std::uint32_t>& safe_codes);
  CycleProgram(const CycleProgram&) = delete;
  CycleProgram& operator=(const CycleProgram&) = delete;

  [[nodiscard]] std::size_t deviceCount() const noexcept { return device_count_; }
  [[nodiscard]] std::size_t actuatorCount() const noexcept { return actuator_count_; }
  [[nodiscard]] DeviceLists& device(std::size_t d) noexcept { return devices_[d]; }
  [[nodiscard]] const DeviceLists& device(std::size_t d) const noexcept { return devices_[d]; }

  [[nodiscard]] Slot counterSlot(std::size_t a) const noexcept { return counter_[a]; }
  [[nodiscard]] Slot adcSlot(std::size_t a) const noexcept { return adc_[a]; }
  [[nodiscard]] Slot dacSlot(std::size_t a) const noexcept { return dac_[a]; }
  [[nodiscard]] bool hasWatchdog() const noexcept { return has_watchdog_; }
  [[nodiscard]] Slot watchdogSlot() const noexcept { return watchdog_; }
  /// INSN_BITS mask of the watchdog line.
  [[nodiscard]] lsampl_t watchdogMask() const noexcept { return watchdog_mask_; }

 private:
  std::size_t device_count_ = 0;
  std::size_t actuator_count_ = 0;
  std::array<DeviceLists, kMaxDaqDevices> devices_{};
  hal::PerJoint<Slot> counter_{};
  hal::PerJoint<Slot> adc_{};
  hal::PerJoint<Slot> dac_{};
  bool has_watchdog_ = false;
  Slot watchdog_{};
  lsampl_t watchdog_mask_ = 0;
};

/// comedi's chanspec of a configured channel: CR_PACK(channel, range, aref).
[[nodiscard]] unsigned chanspecOf(const ChannelRef& ref) noexcept;

}  // namespace skillsynth::drivers::daq
