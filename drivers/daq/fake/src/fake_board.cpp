#include "skillsynth/drivers/daq/fake/fake_board.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace skillsynth::drivers::daq::fake {

// The DaqDevice handed out by FakeBoard::open(): a view of the board.
class FakeDevice final : public DaqDevice {
 public:
  explicit FakeDevice(FakeBoard& board) : board_(&board) {
    board_->open_ = true;
    board_->opens_ += 1;
  }
  ~FakeDevice() override { board_->open_ = false; }
  FakeDevice(const FakeDevice&) = delete;
  FakeDevice& operator=(const FakeDevice&) = delete;

  [[nodiscard]] const std::string& path() const noexcept override { return board_->path_; }
  [[nodiscard]] int subdeviceCount() override {
    return static_cast<int>(board_->subdevices_.size());
  }
  [[nodiscard]] int subdeviceType(unsigned subdevice) override {
    return valid(subdevice) ? board_->subdevices_[subdevice].type : fail(EINVAL);
  }
  [[nodiscard]] int channelCount(unsigned subdevice) override {
    return valid(subdevice) ? static_cast<int>(board_->subdevices_[subdevice].channels.size())
                            : fail(EINVAL);
  }
  [[nodiscard]] std::uint32_t maxData(unsigned subdevice, unsigned /*channel*/) override {
    return valid(subdevice) ? board_->subdevices_[subdevice].maxdata
                            : static_cast<std::uint32_t>(fail(EINVAL) + 1);
  }
  [[nodiscard]] int rangeCount(unsigned subdevice, unsigned /*channel*/) override {
    if (!valid(subdevice)) {
      return fail(EINVAL);
    }
    const auto& r = board_->subdevices_[subdevice].ranges;
    return r.empty() ? 1 : static_cast<int>(r.size());  // comedi's range_digital has one entry
  }
  [[nodiscard]] std::optional<PhysicalRange> range(unsigned subdevice, unsigned /*channel*/,
                                                   unsigned range) override {
    if (!valid(subdevice) || range >= board_->subdevices_[subdevice].ranges.size()) {
      fail(EINVAL);
      return std::nullopt;
    }
    return board_->subdevices_[subdevice].ranges[range];
  }
  int doInsn(comedi_insn& insn) override {
    int error = 0;
    if (insn.insn == INSN_CONFIG) {
      error = board_->runConfig(insn);
    } else {
      RecordedInsn record;
      error = board_->run(insn, record);
    }
    return error == 0 ? static_cast<int>(insn.n) : fail(error);
  }
  [[nodiscard]] int doInsnListFromRt(comedi_insnlist& list) noexcept override {
    FakeBoard& b = *board_;
    b.list_calls_ += 1;
    b.last_list_.clear();
    if (b.fail_lists_ > 0) {
      b.fail_lists_ -= 1;
      return fail(b.fail_lists_error_);
    }
    bool wrote = false;
    for (unsigned i = 0; i < list.n_insns; ++i) {
      comedi_insn& insn = list.insns[i];
      RecordedInsn record;
      const int error = insn.insn == INSN_CONFIG ? b.runConfig(insn) : b.run(insn, record);
      if (error != 0) {
        return fail(error);  // the comedi core stops the list at the first failure
      }
      if (b.last_list_.size() < b.last_list_.capacity()) {
        b.last_list_.push_back(record);
      }
      wrote = wrote || insn.insn == INSN_WRITE || insn.insn == INSN_BITS;
    }
    if (wrote && b.on_write_) {
      b.on_write_(b);
    }
    return static_cast<int>(list.n_insns);
  }
  [[nodiscard]] std::string lastError() override { return std::strerror(board_->last_error_); }

 private:
  [[nodiscard]] bool valid(unsigned subdevice) const noexcept {
    return subdevice < board_->subdevices_.size();
  }
  int fail(int error) noexcept {
    board_->last_error_ = error;
    errno = error;
    return -1;
  }

  FakeBoard* board_;
};

FakeBoard::FakeBoard(std::string path) : path_(std::move(path)) {
  last_list_.reserve(256);
}

FakeBoard::~FakeBoard() = default;

namespace {

std::vector<PhysicalRange> rangesOf(const std::vector<std::pair<double, double>>& ranges_v,
                                    std::uint32_t maxdata) {
  std::vector<PhysicalRange> out;
  out.reserve(ranges_v.size());
  for (const auto& [lo, hi] : ranges_v) {
    out.push_back(PhysicalRange{lo, hi, RangeUnit::kVolt, maxdata});
  }
  return out;
}

}  // namespace

unsigned FakeBoard::addSubdevice(int type, unsigned channels, std::uint32_t maxdata,
                                 const std::vector<std::pair<double, double>>& ranges_v) {
  subdevices_.emplace_back();
  replaceSubdevice(static_cast<unsigned>(subdevices_.size() - 1), type, channels, maxdata,
                   ranges_v);
  return static_cast<unsigned>(subdevices_.size() - 1);
}

void FakeBoard::replaceSubdevice(unsigned index, int type, unsigned channels, std::uint32_t maxdata,
                                 const std::vector<std::pair<double, double>>& ranges_v) {
  Subdevice& s = subdevices_.at(index);
  s = Subdevice{};
  s.type = type;
  s.maxdata = maxdata;
  s.ranges = rangesOf(ranges_v, maxdata);
  s.channels.resize(channels);
}

const FakeBoard::Channel& FakeBoard::at(unsigned subdevice, unsigned channel) const {
  return subdevices_.at(subdevice).channels.at(channel);
}

FakeBoard::Channel& FakeBoard::at(unsigned subdevice, unsigned channel) {
  return subdevices_.at(subdevice).channels.at(channel);
}

void FakeBoard::setInput(unsigned subdevice, unsigned channel, std::uint32_t code) {
  Channel& c = at(subdevice, channel);
  c.input = code;
  c.script.clear();
  c.cursor = 0;
}

void FakeBoard::scriptInput(unsigned subdevice, unsigned channel,
                            std::vector<std::uint32_t> codes) {
  Channel& c = at(subdevice, channel);
  c.script = std::move(codes);
  c.cursor = 0;
}

std::uint32_t FakeBoard::output(unsigned subdevice, unsigned channel) const {
  return at(subdevice, channel).output;
}

const std::vector<std::uint32_t>& FakeBoard::history(unsigned subdevice, unsigned channel) const {
  return at(subdevice, channel).history;
}

std::uint32_t FakeBoard::dioOutputs(unsigned subdevice) const {
  return subdevices_.at(subdevice).dio_outputs;
}

void FakeBoard::failChannel(unsigned subdevice, unsigned channel, int error) {
  at(subdevice, channel).error = error;
}

void FakeBoard::failNextLists(unsigned lists, int error) noexcept {
  fail_lists_ = lists;
  fail_lists_error_ = error;
}

void FakeBoard::clearFailures() noexcept {
  fail_lists_ = 0;
  config_error_ = 0;
  for (Subdevice& s : subdevices_) {
    for (Channel& c : s.channels) {
      c.error = 0;
    }
  }
}

std::unique_ptr<DaqDevice> FakeBoard::open() {
  if (fail_open_) {
    throw std::runtime_error(path_ + ": comedi_open failed: No such file or directory");
  }
  if (open_) {
    throw std::runtime_error(path_ + ": already open");
  }
  return std::make_unique<FakeDevice>(*this);
}

void FakeBoard::recordOutput(unsigned subdevice, unsigned channel, std::uint32_t code) noexcept {
  Channel& c = subdevices_[subdevice].channels[channel];
  c.output = code;
  if (keep_history_) {
    try {
      c.history.push_back(code);
    } catch (...) {  // out of memory in a test: the history is best effort
    }
  }
  if (mirror_fd_ >= 0) {
    const MirrorRecord r{subdevice, channel, code};
    (void)!::write(mirror_fd_, &r, sizeof r);
  }
}

int FakeBoard::run(comedi_insn& insn, RecordedInsn& record) noexcept {
  record = RecordedInsn{insn.insn,
                        insn.subdev,
                        insn.chanspec,
                        insn.n,
                        insn.n > 0 ? insn.data[0] : 0U,
                        insn.n > 1 ? insn.data[1] : 0U};
  if (insn.subdev >= subdevices_.size()) {
    return EINVAL;
  }
  Subdevice& s = subdevices_[insn.subdev];
  const int type = s.type;
  const bool digital = type == COMEDI_SUBD_DIO || type == COMEDI_SUBD_DI || type == COMEDI_SUBD_DO;
  if (insn.insn == INSN_BITS) {
    if (!digital || insn.n != 2) {
      return EINVAL;
    }
    const std::uint32_t mask = insn.data[0];
    const std::uint32_t old = s.dio_state;
    s.dio_state = (s.dio_state & ~mask) | (insn.data[1] & mask);
    for (unsigned ch = 0; ch < s.channels.size() && ch < 32; ++ch) {
      if ((mask >> ch) & 1U) {
        if (s.channels[ch].error != 0) {
          s.dio_state = old;
          return s.channels[ch].error;
        }
        recordOutput(insn.subdev, ch, (s.dio_state >> ch) & 1U);
      }
    }
    insn.data[1] = s.dio_state;
    return 0;
  }
  const unsigned chan = CR_CHAN(insn.chanspec);
  const unsigned range = CR_RANGE(insn.chanspec);
  const std::size_t n_ranges = s.ranges.empty() ? 1 : s.ranges.size();
  if (chan >= s.channels.size() || range >= n_ranges) {
    return EINVAL;
  }
  Channel& c = s.channels[chan];
  if (c.error != 0) {
    return c.error;
  }
  if (insn.insn == INSN_READ) {
    if (type != COMEDI_SUBD_AI && type != COMEDI_SUBD_COUNTER && type != COMEDI_SUBD_AO &&
        !digital) {
      return EINVAL;
    }
    for (unsigned i = 0; i < insn.n; ++i) {
      std::uint32_t v = c.input;
      if (type == COMEDI_SUBD_AO) {
        v = c.output;  // read-back of the last written code, as comedi_test does
      } else if (digital) {
        v = (s.dio_state >> chan) & 1U;
      } else if (!c.script.empty()) {
        v = c.script[c.cursor];
        if (c.cursor + 1 < c.script.size()) {
          c.cursor += 1;
        }
      }
      insn.data[i] = v;
    }
    return 0;
  }
  if (insn.insn == INSN_WRITE) {
    if (type != COMEDI_SUBD_AO && type != COMEDI_SUBD_COUNTER && type != COMEDI_SUBD_DIO &&
        type != COMEDI_SUBD_DO) {
      return EINVAL;
    }
    for (unsigned i = 0; i < insn.n; ++i) {
      if (insn.data[i] > s.maxdata) {
        return EINVAL;  // comedi_fops.c refuses samples above maxdata
      }
    }
    if (insn.n > 0) {
      recordOutput(insn.subdev, chan, insn.data[insn.n - 1]);
    }
    return 0;
  }
  return EINVAL;
}

int FakeBoard::runConfig(comedi_insn& insn) noexcept {
  RecordedInsn record{insn.insn,
                      insn.subdev,
                      insn.chanspec,
                      insn.n,
                      insn.n > 0 ? insn.data[0] : 0U,
                      insn.n > 1 ? insn.data[1] : 0U};
  try {
    configs_.push_back(record);
  } catch (...) {  // out of memory in a test: the record is best effort
  }
  if (config_error_ != 0) {
    return config_error_;
  }
  if (insn.subdev >= subdevices_.size() || insn.n < 1) {
    return EINVAL;
  }
  Subdevice& s = subdevices_[insn.subdev];
  const unsigned chan = CR_CHAN(insn.chanspec);
  if (chan >= s.channels.size()) {
    return EINVAL;
  }
  if (s.channels[chan].error != 0) {
    return s.channels[chan].error;
  }
  const lsampl_t id = insn.data[0];
  if (s.type == COMEDI_SUBD_COUNTER &&
      (id == INSN_CONFIG_SET_COUNTER_MODE || id == INSN_CONFIG_ARM) && insn.n >= 2) {
    return 0;
  }
  if (s.type == COMEDI_SUBD_DIO && id == INSN_CONFIG_DIO_OUTPUT && chan < 32) {
    s.dio_outputs |= 1U << chan;
    return 0;
  }
  if (s.type == COMEDI_SUBD_DIO && id == INSN_CONFIG_DIO_INPUT && chan < 32) {
    s.dio_outputs &= ~(1U << chan);
    return 0;
  }
  return EINVAL;
}

}  // namespace skillsynth::drivers::daq::fake
