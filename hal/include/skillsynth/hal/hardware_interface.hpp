#pragma once
// One robot's hardware backend: the cyclic I/O the RT loop calls every cycle
// (hal/cyclic_io.hpp) and the start-up/shutdown control the set-up thread
// calls (hal/device_control.hpp). The mock plant, the Comedi boards and the
// CAN drives implement it; so can a gmock. The cyclic executive takes only
// the CyclicIo half.

#include "skillsynth/hal/cyclic_io.hpp"
#include "skillsynth/hal/device_control.hpp"

namespace skillsynth::hal {

class HardwareInterface : public CyclicIo, public DeviceControl {};

}  // namespace skillsynth::hal
