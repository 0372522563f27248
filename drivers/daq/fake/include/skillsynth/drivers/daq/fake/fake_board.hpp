#pragma once
// A scripted comedi board in memory, behind DaqDevice: the in-process fake
// peer of the DAQ driver's tests and benchmarks. It interprets instruction
// lists the way the comedi core does (comedi_fops.c: in order, stopping at the
// first failing instruction with EINVAL for a bad subdevice, channel, range,
// an instruction the subdevice does not take or a sample above maxdata), so a
// list the fake runs is a list a board runs.
//
// Inputs are set or scripted per channel (successive reads take successive
// codes and then hold the last); outputs keep their last code and, unless
// turned off, their history. Not thread-safe: inspect it while no loop runs.

#include <comedi.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "skillsynth/drivers/daq/daq_device.hpp"
#include "skillsynth/drivers/daq/physical_range.hpp"

namespace skillsynth::drivers::daq::fake {

/// One instruction as the fake ran it.
struct RecordedInsn {
  unsigned insn = 0;
  unsigned subdevice = 0;
  unsigned chanspec = 0;
  unsigned n = 0;
  lsampl_t word0 = 0;
  lsampl_t word1 = 0;
};

/// One output change, as written to the mirror descriptor (setWriteMirror).
struct MirrorRecord {
  std::uint32_t subdevice;
  std::uint32_t channel;
  std::uint32_t code;  ///< D/A code, or the DIO line's level (0/1)
};

class FakeBoard {
 public:
  explicit FakeBoard(std::string path);
  ~FakeBoard();
  FakeBoard(const FakeBoard&) = delete;
  FakeBoard& operator=(const FakeBoard&) = delete;

  // ---- the board's shape
  /// Adds a subdevice of COMEDI_SUBD_* `type`; `ranges_v` are its ranges in
  /// volts (none for counters and DIO). Returns its index.
  unsigned addSubdevice(int type, unsigned channels, std::uint32_t maxdata,
                        const std::vector<std::pair<double, double>>& ranges_v = {});

  /// Replaces subdevice `index` (to build a board that differs from a layout
  /// in one place).
  void replaceSubdevice(unsigned index, int type, unsigned channels, std::uint32_t maxdata,
                        const std::vector<std::pair<double, double>>& ranges_v = {});

  // ---- inputs
  void setInput(unsigned subdevice, unsigned channel, std::uint32_t code);
  /// Successive reads return `codes` in order, then keep the last.
  void scriptInput(unsigned subdevice, unsigned channel, std::vector<std::uint32_t> codes);

  // ---- outputs
  /// Last code written to an output channel (D/A), or the DIO line's level.
  [[nodiscard]] std::uint32_t output(unsigned subdevice, unsigned channel) const;
  /// Every code written to a channel since open (when history is kept).
  [[nodiscard]] const std::vector<std::uint32_t>& history(unsigned subdevice,
                                                          unsigned channel) const;
  /// Keep per-channel histories (default on); off for benchmarks and the
  /// zero-allocation and signal tests (a history grows).
  void keepHistory(bool keep) noexcept { keep_history_ = keep; }
  /// Also write a MirrorRecord to `fd` for every output change (write(2),
  /// async-signal-safe: lets a parent process watch a child that dies). -1: off.
  void setWriteMirror(int fd) noexcept { mirror_fd_ = fd; }
  /// Called after every successful instruction list that wrote (the test's
  /// plant steps here). Not called from doInsn.
  void onWriteList(std::function<void(FakeBoard&)> callback) { on_write_ = std::move(callback); }

  // ---- faults
  /// Instructions on this channel fail with `error` (errno) until cleared.
  void failChannel(unsigned subdevice, unsigned channel, int error = EIO);
  /// The next `lists` instruction lists fail at their first instruction.
  void failNextLists(unsigned lists, int error = EIO) noexcept;
  /// Configuration instructions (INSN_CONFIG) fail with `error` until cleared.
  void failConfig(int error = EINVAL) noexcept { config_error_ = error; }
  void clearFailures() noexcept;
  /// open() throws, as comedi_open on a missing node.
  void failOpen(bool fail) noexcept { fail_open_ = fail; }

  // ---- bookkeeping
  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  [[nodiscard]] bool isOpen() const noexcept { return open_; }
  [[nodiscard]] std::size_t opens() const noexcept { return opens_; }
  /// doInsnListFromRt calls (one system call each on a real board).
  [[nodiscard]] std::size_t listCalls() const noexcept { return list_calls_; }
  /// The instructions of the last list, as run.
  [[nodiscard]] const std::vector<RecordedInsn>& lastList() const noexcept { return last_list_; }
  /// Every INSN_CONFIG instruction, as run.
  [[nodiscard]] const std::vector<RecordedInsn>& configs() const noexcept { return configs_; }
  /// DIO lines configured as outputs (bit per channel).
  [[nodiscard]] std::uint32_t dioOutputs(unsigned subdevice) const;

  /// A DaqDevice on this board; the board counts as open until it is destroyed.
  /// @throws std::runtime_error after failOpen(true) or while open.
  [[nodiscard]] std::unique_ptr<DaqDevice> open();

 private:
  friend class FakeDevice;
  struct Channel {
    std::uint32_t input = 0;
    std::vector<std::uint32_t> script;
    std::size_t cursor = 0;
    std::uint32_t output = 0;
    std::vector<std::uint32_t> history;
    int error = 0;
  };
  struct Subdevice {
    int type = COMEDI_SUBD_UNUSED;
    std::uint32_t maxdata = 0;
    std::vector<PhysicalRange> ranges;
    std::vector<Channel> channels;
    std::uint32_t dio_outputs = 0;
    std::uint32_t dio_state = 0;
  };

  [[nodiscard]] const Channel& at(unsigned subdevice, unsigned channel) const;
  Channel& at(unsigned subdevice, unsigned channel);
  int run(comedi_insn& insn, RecordedInsn& record) noexcept;  // 0 or an errno
  int runConfig(comedi_insn& insn) noexcept;
  void recordOutput(unsigned subdevice, unsigned channel, std::uint32_t code) noexcept;

  std::string path_;
  std::vector<Subdevice> subdevices_;
  bool keep_history_ = true;
  int mirror_fd_ = -1;
  std::function<void(FakeBoard&)> on_write_;
  unsigned fail_lists_ = 0;
  int fail_lists_error_ = 0;
  int config_error_ = 0;
  bool fail_open_ = false;
  bool open_ = false;
  std::size_t opens_ = 0;
  std::size_t list_calls_ = 0;
  std::vector<RecordedInsn> last_list_;
  std::vector<RecordedInsn> configs_;
  int last_error_ = 0;
};

}  // namespace skillsynth::drivers::daq::fake
