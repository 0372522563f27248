#include "skillsynth/drivers/daq/cycle_program.hpp"

#include <stdexcept>
#include <string>

namespace skillsynth::drivers::daq {

unsigned chanspecOf(const ChannelRef& ref) noexcept {
  return CR_PACK(ref.channel, ref.range, static_cast<unsigned>(ref.aref));
}

CycleProgram::CycleProgram(const DaqConfig& config, std::size_t actuator_count,
                           const hal::PerJoint<std::uint32_t>& safe_codes)
    : device_count_(config.devices.size()), actuator_count_(actuator_count) {
  if (device_count_ > kMaxDaqDevices) {
    throw std::invalid_argument("the DAQ layout names " + std::to_string(device_count_) +
                                " devices, at most " + std::to_string(kMaxDaqDevices) +
                                " are supported");
  }
  if (actuator_count > hal::kMaxJoints || config.counters.size() != actuator_count ||
      config.adc.size() != actuator_count || config.dac.size() != actuator_count) {
    throw std::invalid_argument(
        "the DAQ layout does not have one counter, A/D and D/A channel "
        "per actuator");
  }
  const auto slot = [](std::size_t device, std::size_t insn) {
    return Slot{static_cast<std::uint8_t>(device), static_cast<std::uint16_t>(insn)};
  };
  for (std::size_t a = 0; a < actuator_count; ++a) {
    const ChannelRef& c = config.counters[a];
    // Counters take no range or reference: chanspec is the channel alone.
    counter_[a] = slot(c.device, devices_[c.device].reads.add(INSN_READ, c.subdevice,
                                                              CR_PACK(c.channel, 0, 0), 1));
    const ChannelRef& in = config.adc[a];
    adc_[a] =
        slot(in.device, devices_[in.device].reads.add(INSN_READ, in.subdevice, chanspecOf(in), 1));
  }
  for (std::size_t a = 0; a < actuator_count; ++a) {
    const ChannelRef& out = config.dac[a];
    DeviceLists& lists = devices_[out.device];
    dac_[a] = slot(out.device, lists.writes.add(INSN_WRITE, out.subdevice, chanspecOf(out), 1));
    const std::size_t s = lists.safe.add(INSN_WRITE, out.subdevice, chanspecOf(out), 1);
    lists.safe.word(s) = safe_codes[a];
    lists.writes.word(dac_[a].insn) = safe_codes[a];  // until the first command
  }
  if (config.watchdog) {
    const ChannelRef& w = *config.watchdog;
    DeviceLists& lists = devices_[w.device];
    // INSN_BITS: word 0 selects the lines to change, word 1 their levels; the
    // chanspec's channel is the base line, 0 so that the mask is the channel's bit.
    watchdog_mask_ = lsampl_t{1} << w.channel;
    has_watchdog_ = true;
    watchdog_ = slot(w.device, lists.writes.add(INSN_BITS, w.subdevice, 0, 2));
    lists.writes.word(watchdog_.insn, 0) = watchdog_mask_;
    lists.writes.word(watchdog_.insn, 1) = 0;
    const std::size_t s = lists.safe.add(INSN_BITS, w.subdevice, 0, 2);
    lists.safe.word(s, 0) = watchdog_mask_;
    lists.safe.word(s, 1) = 0;
  }
}

}  // namespace skillsynth::drivers::daq
