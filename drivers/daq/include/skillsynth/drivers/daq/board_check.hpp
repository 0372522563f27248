#pragma once
// Start-up checks and configuration of the boards a DAQ layout names: every
// subdevice's type, every channel's existence, width and range against the
// configuration and the robot description, then the counters set to their
// counting mode and armed and the watchdog line made an output. Non-RT.

#include <stdexcept>
#include <string>
#include <vector>

#include "skillsynth/drivers/daq/daq_config.hpp"
#include "skillsynth/drivers/daq/daq_device.hpp"
#include "skillsynth/drivers/daq/physical_range.hpp"
#include "skillsynth/hal/joint_types.hpp"
#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::drivers::daq {

/// A board does not match the layout, or refused a configuration step.
/// what() reads `DEVICE subdevice S channel C (ROLE of actuator NAME, FILE:LINE): problem`.
class DaqStartupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What start-up learnt from the boards, per actuator.
struct BoardRanges {
  hal::PerJoint<PhysicalRange> adc{};
  hal::PerJoint<PhysicalRange> dac{};
};

/// Checks the boards against `config` and `robot` (devices[i] is the opened
/// config.devices[i]):
///   counters  COMEDI_SUBD_COUNTER, maxdata 2^encoder.counter_bits - 1
///   A/D       COMEDI_SUBD_AI, range in volts equal to adc.volts_min/max,
///             maxdata 2^adc.bits - 1 (the codes go to the HAL unconverted)
///   D/A       COMEDI_SUBD_AO, range in volts covering output.min/max and safe_v
///   watchdog  COMEDI_SUBD_DIO or COMEDI_SUBD_DO
/// @returns the A/D and D/A ranges as the boards report them.
/// @throws DaqStartupError for the first mismatch.
[[nodiscard]] BoardRanges checkBoards(const DaqConfig& config, const hal::RobotConfig& robot,
                                      const std::vector<DaqDevice*>& devices);

/// Sets every counter to the configured mode (INSN_CONFIG_SET_COUNTER_MODE,
/// NI general-purpose counter bits: quadrature X4, hardware up/down) and arms
/// it (INSN_CONFIG_ARM, immediate); configures the watchdog line as an output
/// (INSN_CONFIG_DIO_OUTPUT). @throws DaqStartupError naming the refused step.
void configureBoards(const DaqConfig& config, const hal::RobotConfig& robot,
                     const std::vector<DaqDevice*>& devices);

/// The INSN_CONFIG_SET_COUNTER_MODE bits of `mode` (comedi.h, ni_gpct_mode_bits).
[[nodiscard]] unsigned counterModeBits(CounterMode mode) noexcept;

}  // namespace skillsynth::drivers::daq
