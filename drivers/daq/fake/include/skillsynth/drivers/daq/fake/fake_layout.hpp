#pragma once
// Fake boards shaped after a DAQ layout: every subdevice the layout names
// exists with the type, width and range the start-up checks want, so tests
// and benchmarks start from a board set that passes and change one thing.

#include <memory>
#include <vector>

#include "skillsynth/drivers/daq/daq_config.hpp"
#include "skillsynth/drivers/daq/daq_hardware.hpp"
#include "skillsynth/drivers/daq/fake/fake_board.hpp"
#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::drivers::daq::fake {

/// One FakeBoard per configured device, in config.devices order.
struct FakeBoardSet {
  std::vector<std::unique_ptr<FakeBoard>> boards;

  /// Opens the board of a configured device (by path). The set must outlive
  /// the DaqHardware using it.
  [[nodiscard]] DeviceOpener opener();
  [[nodiscard]] FakeBoard& board(std::size_t device) { return *boards.at(device); }
};

/// Counters: COMEDI_SUBD_COUNTER, maxdata 2^counter_bits - 1. A/D:
/// COMEDI_SUBD_AI with the robot's adc range at the configured range index
/// (+-5 V at the others), maxdata 2^adc.bits - 1, inputs at mid-scale. D/A:
/// COMEDI_SUBD_AO, 16 bits, +-10 V at the configured index. Watchdog: a
/// 32-line COMEDI_SUBD_DIO. Subdevices the layout does not use are unused.
[[nodiscard]] FakeBoardSet fakeBoardsFor(const DaqConfig& config, const hal::RobotConfig& robot);

}  // namespace skillsynth::drivers::daq::fake
