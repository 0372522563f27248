#pragma once
// The backend interface of one DAQ board: the queries and configuration
// instructions of start-up, and the one call of the cycle, an instruction
// list. It speaks comedi's own data structures (comedi.h: comedi_insn,
// comedi_insnlist, subdevice types, chanspecs), so the driver above builds the
// same instruction lists whatever the backend: comedi/ runs them through
// comedilib on a real board (or the kernel's comedi_test), fake/ interprets
// them against a scripted board in memory.

#include <comedi.h>

#include <cstdint>
#include <optional>
#include <string>

#include "skillsynth/drivers/daq/physical_range.hpp"

namespace skillsynth::drivers::daq {

/// One opened board. The start-up queries are non-RT; doInsnListFromRt is
/// the only call made from the RT thread. Closing is the destructor's job.
class DaqDevice {
 public:
  virtual ~DaqDevice() = default;
  DaqDevice() = default;
  DaqDevice(const DaqDevice&) = delete;
  DaqDevice& operator=(const DaqDevice&) = delete;

  /// The path the board was opened by, for messages.
  [[nodiscard]] virtual const std::string& path() const noexcept = 0;

  // ---- start-up queries (non-RT). -1 / nullopt on error, then lastError().
  [[nodiscard]] virtual int subdeviceCount() = 0;
  /// COMEDI_SUBD_* of `subdevice`.
  [[nodiscard]] virtual int subdeviceType(unsigned subdevice) = 0;
  [[nodiscard]] virtual int channelCount(unsigned subdevice) = 0;
  /// Top code of a channel; 0 on error.
  [[nodiscard]] virtual std::uint32_t maxData(unsigned subdevice, unsigned channel) = 0;
  [[nodiscard]] virtual int rangeCount(unsigned subdevice, unsigned channel) = 0;
  /// The range table entry `range` of a channel, with the channel's maxdata.
  [[nodiscard]] virtual std::optional<PhysicalRange> range(unsigned subdevice, unsigned channel,
                                                           unsigned range) = 0;

  /// Runs one instruction (INSN_CONFIG_* at start-up, single reads and writes
  /// in tests). Non-RT. Returns what comedi_do_insn returns (n or the number
  /// of samples, -1 on error).
  virtual int doInsn(comedi_insn& insn) = 0;

  /// Runs `list` in one system call, in order, stopping at the first failing
  /// instruction: returns the number of instructions run, -1 when one failed
  /// (comedi_do_insnlist). RT: bounded, no allocation.
  [[nodiscard]] virtual int doInsnListFromRt(comedi_insnlist& list) noexcept = 0;

  /// Text of the last error of this device (comedi_strerror). Non-RT.
  [[nodiscard]] virtual std::string lastError() = 0;
};

}  // namespace skillsynth::drivers::daq
