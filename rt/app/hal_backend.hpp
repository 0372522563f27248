#pragma once
// The hardware behind skillsynth-rt's loop, as --hal chose it: the bench
// mock, the MuJoCo physics bench, the Gifu Hand's comedi boards, simulated
// CAN buses (--can-sim) or SocketCAN. One object owns whichever it is, so the
// RT program deals with one HardwareInterface and one lifetime. Built before
// the RT thread exists (it allocates); nothing here runs in the loop.

#include <memory>
#include <string>

#include "rt_arguments.hpp"
#include "skillsynth/can/can_config.hpp"
#include "skillsynth/drivers/daq/daq_config.hpp"
#include "skillsynth/hal/hardware_interface.hpp"
#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::hal::mock {
class MockHardware;
}  // namespace skillsynth::hal::mock

namespace skillsynth::rt::app {

class HalBackend {
 public:
  /// Opens the backend of args.hal (args.can_sim, args.can_interfaces,
  /// args.mock_referenced, args.mujoco_model). `daq` and `can` are the
  /// description's sections, loaded only for their backend. Throws
  /// std::invalid_argument on a description the backend refuses and
  /// std::runtime_error on hardware or a model that cannot be opened.
  HalBackend(const RtArguments& args, const hal::RobotConfig& config,
             const drivers::daq::DaqConfig& daq, const can::CanConfig& can);
  ~HalBackend();
  HalBackend(const HalBackend&) = delete;
  HalBackend& operator=(const HalBackend&) = delete;

  [[nodiscard]] hal::HardwareInterface& hardware() noexcept { return *hardware_; }

  /// The bench mock when --hal mock, else null: only it can say what its
  /// actuators got last.
  [[nodiscard]] const hal::mock::MockHardware* mock() const noexcept;

  /// What the CAN backend knows of a fault (a drive's emergency, a bus
  /// error); empty on the other backends.
  [[nodiscard]] std::string canFaultReport() const;

 private:
  struct Owned;
  std::unique_ptr<Owned> owned_;
  hal::HardwareInterface* hardware_ = nullptr;
};

}  // namespace skillsynth::rt::app
