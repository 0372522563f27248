#pragma once
// What skillsynth-rt's run reads and derives before it opens anything: the
// description (each section only for the backend that needs it) with the
// command line's overrides, the built-in reference's options, the DDS
// security decision, and the options of the comms and the executive. Every
// refusal here is a BadInput: nothing has been opened, nothing moves.

#include <stdexcept>

#include "rt_arguments.hpp"
#include "skillsynth/can/can_config.hpp"
#include "skillsynth/drivers/daq/daq_config.hpp"
#include "skillsynth/hal/robot_config.hpp"
#include "skillsynth/hal/stored_offsets.hpp"
#include "skillsynth/rt/comms/dds_comms.hpp"
#include "skillsynth/rt/cyclic_executive.hpp"
#include "skillsynth/rt/reference_source.hpp"

namespace skillsynth::rt::app {

/// A refusal before anything is opened: said as "skillsynth-rt: <what>",
/// exit kExitBadInput.
class BadInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunInputs {
  hal::RobotConfig config;  ///< --priority and --cpu applied
  drivers::daq::DaqConfig daq;
  hal::StoredOffsets offsets;
  can::CanConfig can;
};

/// Throws BadInput naming the file (and --offsets) or the conflicting option.
[[nodiscard]] RunInputs loadInputs(const RtArguments& args);
/// Throws BadInput when --source reference would enable real hardware
/// without --auto-enable.
[[nodiscard]] ReferenceOptions referenceOptions(const RtArguments& args);
/// Security before anything is opened: a controller with bad security files
/// never starts, and one without any says so whenever it is reachable.
/// Throws BadInput.
void checkDdsSecurity(const RtArguments& args);
[[nodiscard]] DdsCommsOptions commsOptions(const RtArguments& args, const hal::RobotConfig& config);
[[nodiscard]] ExecutiveOptions executiveOptions(const RtArguments& args,
                                                const hal::RobotConfig& config);

}  // namespace skillsynth::rt::app
