#include "skillsynth/drivers/daq/board_check.hpp"

#include <cmath>
#include <sstream>

namespace skillsynth::drivers::daq {
namespace {

// comedi keeps ranges in microvolts (comedi_krange) and comedilib scales them
// by 1e-6, so -10 V may come back as -10.000000000000002.
constexpr double kRangeToleranceV = 1e-6;

std::string subdeviceTypeName(int type) {
  switch (type) {
    case COMEDI_SUBD_UNUSED:
      return "unused";
    case COMEDI_SUBD_AI:
      return "an analogue input";
    case COMEDI_SUBD_AO:
      return "an analogue output";
    case COMEDI_SUBD_DI:
      return "a digital input";
    case COMEDI_SUBD_DO:
      return "a digital output";
    case COMEDI_SUBD_DIO:
      return "a digital I/O";
    case COMEDI_SUBD_COUNTER:
      return "a counter";
    case COMEDI_SUBD_TIMER:
      return "a timer";
    default:
      return "of comedi type " + std::to_string(type);
  }
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Names one configured channel in every message.
struct Site {
  const DaqConfig& config;
  const ChannelRef& ref;
  std::string role;  // "A/D of actuator index_prox"

  [[noreturn]] void fail(const std::string& problem) const {
    throw DaqStartupError(config.devices[ref.device].path + " subdevice " +
                          std::to_string(ref.subdevice) + " channel " +
                          std::to_string(ref.channel) + " (" + role + ", " + ref.where +
                          "): " + problem);
  }
};

// Subdevice exists with one of the wanted types; channel exists.
void checkChannel(const Site& site, DaqDevice& dev, std::initializer_list<int> types,
                  const char* wanted) {
  const int n_sub = dev.subdeviceCount();
  if (n_sub < 0) {
    site.fail("cannot read the board's subdevices: " + dev.lastError());
  }
  if (site.ref.subdevice >= static_cast<unsigned>(n_sub)) {
    site.fail("no such subdevice (the board has " + std::to_string(n_sub) + ")");
  }
  const int type = dev.subdeviceType(site.ref.subdevice);
  bool ok = false;
  for (const int t : types) {
    ok = ok || t == type;
  }
  if (!ok) {
    site.fail("the subdevice is " + subdeviceTypeName(type) + ", the configuration needs " +
              wanted);
  }
  const int n_chan = dev.channelCount(site.ref.subdevice);
  if (n_chan < 0 || site.ref.channel >= static_cast<unsigned>(n_chan)) {
    site.fail("no such channel (the subdevice has " + std::to_string(n_chan) + ")");
  }
}

PhysicalRange checkedRange(const Site& site, DaqDevice& dev) {
  const int n_ranges = dev.rangeCount(site.ref.subdevice, site.ref.channel);
  if (n_ranges < 0 || site.ref.range >= static_cast<unsigned>(n_ranges)) {
    site.fail("no range " + std::to_string(site.ref.range) + " (the channel has " +
              std::to_string(n_ranges) + ")");
  }
  const std::optional<PhysicalRange> r =
      dev.range(site.ref.subdevice, site.ref.channel, site.ref.range);
  if (!r) {
    site.fail("cannot read range " + std::to_string(site.ref.range) + ": " + dev.lastError());
  }
  if (r->unit != RangeUnit::kVolt) {
    site.fail("range " + std::to_string(site.ref.range) + " is not in volts");
  }
  return *r;
}

std::uint32_t topCode(unsigned bits) {
  return bits >= 32 ? 0xFFFF'FFFFU : ((std::uint32_t{1} << bits) - 1U);
}

std::string rangeText(const PhysicalRange& r) {
  return "[" + fmt(r.min) + ", " + fmt(r.max) + "] V";
}

}  // namespace

unsigned counterModeBits(CounterMode mode) noexcept {
  switch (mode) {
    case CounterMode::kQuadratureX4:
      break;
  }
  // comedi.h ni_gpct_mode_bits: count every edge of A and B, direction from
  // the A/B phase (the encoder decides up or down, not a fixed direction).
  return NI_GPCT_COUNTING_MODE_QUADRATURE_X4_BITS | NI_GPCT_COUNTING_DIRECTION_HW_UP_DOWN_BITS;
}

BoardRanges checkBoards(const DaqConfig& config, const hal::RobotConfig& robot,
                        const std::vector<DaqDevice*>& devices) {
  BoardRanges ranges;
  for (std::size_t a = 0; a < robot.actuators.size(); ++a) {
    const hal::ActuatorConfig& act = robot.actuators[a];

    const Site counter{config, config.counters[a], "counter of actuator " + act.name};
    DaqDevice& cdev = *devices[counter.ref.device];
    checkChannel(counter, cdev, {COMEDI_SUBD_COUNTER}, "a counter");
    const std::uint32_t cmax = cdev.maxData(counter.ref.subdevice, counter.ref.channel);
    if (cmax != topCode(act.encoder.counter_bits)) {
      counter.fail("the counter's maxdata is " + std::to_string(cmax) +
                   ", the robot description "
                   "says encoder.counter_bits " +
                   std::to_string(act.encoder.counter_bits) + " (maxdata " +
                   std::to_string(topCode(act.encoder.counter_bits)) + ")");
    }

    const Site adc{config, config.adc[a], "A/D of actuator " + act.name};
    DaqDevice& adev = *devices[adc.ref.device];
    checkChannel(adc, adev, {COMEDI_SUBD_AI}, "an analogue input");
    const PhysicalRange ar = checkedRange(adc, adev);
    if (std::abs(ar.min - act.adc.volts_min) > kRangeToleranceV ||
        std::abs(ar.max - act.adc.volts_max) > kRangeToleranceV) {
      adc.fail("range " + std::to_string(adc.ref.range) + " is " + rangeText(ar) +
               ", the robot description's adc is [" + fmt(act.adc.volts_min) + ", " +
               fmt(act.adc.volts_max) + "] V");
    }
    if (ar.maxdata != topCode(act.adc.bits)) {
      adc.fail("maxdata is " + std::to_string(ar.maxdata) +
               ", the robot description says adc.bits " + std::to_string(act.adc.bits) +
               " (maxdata " + std::to_string(topCode(act.adc.bits)) + ")");
    }
    ranges.adc[a] = ar;

    const Site dac{config, config.dac[a], "D/A of actuator " + act.name};
    DaqDevice& ddev = *devices[dac.ref.device];
    checkChannel(dac, ddev, {COMEDI_SUBD_AO}, "an analogue output");
    const PhysicalRange dr = checkedRange(dac, ddev);
    if (dr.min > act.output.min + kRangeToleranceV || dr.max < act.output.max - kRangeToleranceV) {
      dac.fail("range " + std::to_string(dac.ref.range) + " is " + rangeText(dr) +
               ", narrower than the robot description's output [" + fmt(act.output.min) + ", " +
               fmt(act.output.max) + "] V");
    }
    if (config.safe_v < dr.min - kRangeToleranceV || config.safe_v > dr.max + kRangeToleranceV) {
      dac.fail("range " + rangeText(dr) + " cannot output the safe value " + fmt(config.safe_v) +
               " V");
    }
    ranges.dac[a] = dr;
  }
  if (config.watchdog) {
    const Site wd{config, *config.watchdog, "watchdog output"};
    checkChannel(wd, *devices[wd.ref.device], {COMEDI_SUBD_DIO, COMEDI_SUBD_DO},
                 "a digital output");
  }
  return ranges;
}

void configureBoards(const DaqConfig& config, const hal::RobotConfig& robot,
                     const std::vector<DaqDevice*>& devices) {
  for (std::size_t a = 0; a < robot.actuators.size(); ++a) {
    const Site site{config, config.counters[a], "counter of actuator " + robot.actuators[a].name};
    DaqDevice& dev = *devices[site.ref.device];
    // comedilib's comedi_set_counter_mode and comedi_arm, as instructions.
    lsampl_t mode[2] = {INSN_CONFIG_SET_COUNTER_MODE, counterModeBits(config.counter_mode)};
    comedi_insn insn{};
    insn.insn = INSN_CONFIG;
    insn.n = 2;
    insn.data = mode;
    insn.subdev = site.ref.subdevice;
    insn.chanspec = CR_PACK(site.ref.channel, 0, 0);
    if (dev.doInsn(insn) < 0) {
      site.fail("refused quadrature X4 counting (INSN_CONFIG_SET_COUNTER_MODE): " +
                dev.lastError());
    }
    lsampl_t arm[2] = {INSN_CONFIG_ARM, NI_GPCT_ARM_IMMEDIATE};
    insn.data = arm;
    if (dev.doInsn(insn) < 0) {
      site.fail("refused to arm (INSN_CONFIG_ARM): " + dev.lastError());
    }
  }
  if (config.watchdog) {
    const Site site{config, *config.watchdog, "watchdog output"};
    DaqDevice& dev = *devices[site.ref.device];
    if (dev.subdeviceType(site.ref.subdevice) != COMEDI_SUBD_DIO) {
      return;  // a DO subdevice is an output already and may refuse the instruction
    }
    lsampl_t output[1] = {INSN_CONFIG_DIO_OUTPUT};
    comedi_insn insn{};
    insn.insn = INSN_CONFIG;
    insn.n = 1;
    insn.data = output;
    insn.subdev = site.ref.subdevice;
    insn.chanspec = CR_PACK(site.ref.channel, 0, 0);
    if (dev.doInsn(insn) < 0) {
      site.fail("refused to become an output (INSN_CONFIG_DIO_OUTPUT): " + dev.lastError());
    }
  }
}

}  // namespace skillsynth::drivers::daq
