#pragma once
// Where each actuator's signals are on the DAQ boards, as loaded from the
// `daq:` section of a robot description (daq_config_loader.hpp). Plain
// structs, read once at start-up (non-RT).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace skillsynth::drivers::daq {

/// Analogue reference of a channel (comedi AREF_GROUND .. AREF_OTHER, same order).
enum class Aref : std::uint8_t { kGround = 0, kCommon = 1, kDifferential = 2, kOther = 3 };

/// Counting mode of the encoder counters. Only quadrature X4 (every edge of A
/// and B counts, direction from the phase) is used by the Gifu Hand's boards.
enum class CounterMode : std::uint8_t { kQuadratureX4 };

/// One comedi device (a board), opened by path.
struct DaqDeviceConfig {
  std::string name;  ///< referred to by the channel lists
  std::string path;  ///< e.g. /dev/comedi0
};

/// One channel of one subdevice. `where` is `file:line` of its entry, so that
/// start-up errors can point back into the configuration.
struct ChannelRef {
  std::size_t device = 0;  ///< index into DaqConfig::devices
  unsigned subdevice = 0;
  unsigned channel = 0;
  unsigned range = 0;  ///< comedi range index (unused for counters and DIO)
  Aref aref = Aref::kGround;
  std::string where;
};

struct DaqConfig {
  std::string source_file;  ///< the file the `daq:` section was read from
  std::vector<DaqDeviceConfig> devices;
  CounterMode counter_mode = CounterMode::kQuadratureX4;
  /// Per actuator, in the robot description's actuator order.
  std::vector<ChannelRef> counters;
  std::vector<ChannelRef> adc;
  std::vector<ChannelRef> dac;
  /// D/A value written at start, on stop and on every fault, V.
  double safe_v = 0.0;
  /// Digital output toggled every cycle for an external watchdog relay.
  std::optional<ChannelRef> watchdog;
};

}  // namespace skillsynth::drivers::daq
