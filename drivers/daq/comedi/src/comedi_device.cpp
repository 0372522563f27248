#include "skillsynth/drivers/daq/comedi/comedi_device.hpp"

#include <comedilib.h>

#include <stdexcept>

namespace skillsynth::drivers::daq {
namespace {

RangeUnit unitOf(unsigned comedi_unit) {
  switch (comedi_unit) {
    case UNIT_volt:
      return RangeUnit::kVolt;
    case UNIT_mA:
      return RangeUnit::kMilliAmpere;
    default:
      return RangeUnit::kNone;
  }
}

class ComediDevice final : public DaqDevice {
 public:
  ComediDevice(comedi_t* handle, std::string path) : handle_(handle), path_(std::move(path)) {}
  ~ComediDevice() override { comedi_close(handle_); }
  ComediDevice(const ComediDevice&) = delete;
  ComediDevice& operator=(const ComediDevice&) = delete;

  [[nodiscard]] const std::string& path() const noexcept override { return path_; }
  [[nodiscard]] int subdeviceCount() override { return comedi_get_n_subdevices(handle_); }
  [[nodiscard]] int subdeviceType(unsigned subdevice) override {
    return comedi_get_subdevice_type(handle_, subdevice);
  }
  [[nodiscard]] int channelCount(unsigned subdevice) override {
    return comedi_get_n_channels(handle_, subdevice);
  }
  [[nodiscard]] std::uint32_t maxData(unsigned subdevice, unsigned channel) override {
    return comedi_get_maxdata(handle_, subdevice, channel);
  }
  [[nodiscard]] int rangeCount(unsigned subdevice, unsigned channel) override {
    return comedi_get_n_ranges(handle_, subdevice, channel);
  }
  [[nodiscard]] std::optional<PhysicalRange> range(unsigned subdevice, unsigned channel,
                                                   unsigned range) override {
    const comedi_range* r = comedi_get_range(handle_, subdevice, channel, range);
    const lsampl_t maxdata = comedi_get_maxdata(handle_, subdevice, channel);
    if (r == nullptr || maxdata == 0) {
      return std::nullopt;
    }
    return PhysicalRange{r->min, r->max, unitOf(r->unit), maxdata};
  }
  int doInsn(comedi_insn& insn) override { return comedi_do_insn(handle_, &insn); }
  // comedi_do_insnlist is one ioctl(COMEDI_INSNLIST) on the device's file
  // descriptor (comedilib lib/comedi.c): no allocation, so RT-safe.
  [[nodiscard]] int doInsnListFromRt(comedi_insnlist& list) noexcept override {
    return comedi_do_insnlist(handle_, &list);
  }
  [[nodiscard]] std::string lastError() override { return comedi_strerror(comedi_errno()); }

 private:
  comedi_t* handle_;
  std::string path_;
};

}  // namespace

std::unique_ptr<DaqDevice> openComediDevice(const std::string& path) {
  comedi_t* handle = comedi_open(path.c_str());
  if (handle == nullptr) {
    throw std::runtime_error(path + ": comedi_open failed: " + comedi_strerror(comedi_errno()) +
                             " (is the board's comedi driver loaded and the node readable?)");
  }
  return std::make_unique<ComediDevice>(handle, path);
}

}  // namespace skillsynth::drivers::daq
