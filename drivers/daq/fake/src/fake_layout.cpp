#include "skillsynth/drivers/daq/fake/fake_layout.hpp"

#include <algorithm>
#include <stdexcept>

namespace skillsynth::drivers::daq::fake {
namespace {

std::uint32_t topCode(unsigned bits) {
  return bits >= 32 ? 0xFFFF'FFFFU : ((std::uint32_t{1} << bits) - 1U);
}

struct SubdeviceSpec {
  int type = COMEDI_SUBD_UNUSED;
  unsigned channels = 1;
  std::uint32_t maxdata = 1;
  unsigned range_index = 0;
  std::pair<double, double> range{-10.0, 10.0};
};

void want(std::vector<SubdeviceSpec>& subs, const ChannelRef& ref, int type, std::uint32_t maxdata,
          std::pair<double, double> range) {
  if (subs.size() <= ref.subdevice) {
    subs.resize(ref.subdevice + 1);
  }
  SubdeviceSpec& s = subs[ref.subdevice];
  s.type = type;
  s.channels = std::max(s.channels, ref.channel + 1);
  s.maxdata = maxdata;
  s.range_index = ref.range;
  s.range = range;
}

}  // namespace

DeviceOpener FakeBoardSet::opener() {
  return [this](const DaqDeviceConfig& device) -> std::unique_ptr<DaqDevice> {
    for (const auto& b : boards) {
      if (b->path() == device.path) {
        return b->open();
      }
    }
    throw std::runtime_error(device.path + ": no such fake board");
  };
}

FakeBoardSet fakeBoardsFor(const DaqConfig& config, const hal::RobotConfig& robot) {
  std::vector<std::vector<SubdeviceSpec>> specs(config.devices.size());
  for (std::size_t a = 0; a < robot.actuators.size(); ++a) {
    const hal::ActuatorConfig& act = robot.actuators[a];
    want(specs[config.counters[a].device], config.counters[a], COMEDI_SUBD_COUNTER,
         topCode(act.encoder.counter_bits), {0.0, 0.0});
    want(specs[config.adc[a].device], config.adc[a], COMEDI_SUBD_AI, topCode(act.adc.bits),
         {act.adc.volts_min, act.adc.volts_max});
    want(specs[config.dac[a].device], config.dac[a], COMEDI_SUBD_AO, 0xFFFF, {-10.0, 10.0});
  }
  if (config.watchdog) {
    want(specs[config.watchdog->device], *config.watchdog, COMEDI_SUBD_DIO, 1, {0.0, 0.0});
    specs[config.watchdog->device][config.watchdog->subdevice].channels = 32;
  }
  FakeBoardSet set;
  for (std::size_t d = 0; d < config.devices.size(); ++d) {
    auto board = std::make_unique<FakeBoard>(config.devices[d].path);
    for (std::size_t s = 0; s < specs[d].size(); ++s) {
      const SubdeviceSpec& spec = specs[d][s];
      std::vector<std::pair<double, double>> ranges;
      if (spec.type == COMEDI_SUBD_AI || spec.type == COMEDI_SUBD_AO) {
        ranges.assign(spec.range_index + 1, {-5.0, 5.0});
        ranges[spec.range_index] = spec.range;
      }
      const unsigned index = board->addSubdevice(spec.type, spec.channels, spec.maxdata, ranges);
      if (spec.type == COMEDI_SUBD_AI) {
        for (unsigned c = 0; c < spec.channels; ++c) {
          board->setInput(index, c, spec.maxdata / 2 + 1);  // about 0 V: not saturated
        }
      }
    }
    set.boards.push_back(std::move(board));
  }
  return set;
}

}  // namespace skillsynth::drivers::daq::fake
