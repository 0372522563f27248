#include "hal_backend.hpp"

#include <stdexcept>

#include "skillsynth/can/can_backend.hpp"
#include "skillsynth/can/sim/virtual_can_rig.hpp"
#include "skillsynth/drivers/daq/comedi/comedi_device.hpp"
#include "skillsynth/drivers/daq/daq_hardware.hpp"
#include "skillsynth/hal/mock/mock_hardware.hpp"
#if SKILLSYNTH_WITH_MUJOCO
#include "skillsynth/hal/mujoco/mujoco_hardware.hpp"
#endif

namespace skillsynth::rt::app {

namespace daq = skillsynth::drivers::daq;

// One of these is set; the scene is declared before the hardware that holds
// a reference to it, so it goes last.
struct HalBackend::Owned {
  std::unique_ptr<hal::mock::MockHardware> mock;
#if SKILLSYNTH_WITH_MUJOCO
  std::unique_ptr<hal::mujoco::MujocoScene> mujoco_scene;
  std::unique_ptr<hal::mujoco::MujocoHardware> mujoco;
#endif
  std::unique_ptr<can::CanBackend> can_backend;
  std::unique_ptr<can::sim::VirtualCanRig> can_rig;
  std::unique_ptr<daq::DaqHardware> daq_hardware;
};

HalBackend::HalBackend(const RtArguments& args, const hal::RobotConfig& config,
                       const daq::DaqConfig& daq, const can::CanConfig& can)
    : owned_(std::make_unique<Owned>()) {
  Owned& o = *owned_;
  if (args.hal == "mock") {
    hal::mock::MockOptions mock_options;
    mock_options.referenced_at_start = args.mock_referenced;
    o.mock = std::make_unique<hal::mock::MockHardware>(config, mock_options);
    hardware_ = o.mock.get();
  } else if (args.hal == "mujoco") {
#if SKILLSYNTH_WITH_MUJOCO
    o.mujoco_scene = std::make_unique<hal::mujoco::MujocoScene>(
        hal::mujoco::MujocoScene::fromFile(args.mujoco_model));
    o.mujoco = std::make_unique<hal::mujoco::MujocoHardware>(config, *o.mujoco_scene,
                                                             hal::mujoco::MujocoOptions{});
    hardware_ = o.mujoco.get();
#else
    // The physics bench is a workstation tool; the arm64 cross build leaves it out.
    throw std::runtime_error(
        "this skillsynth-rt was built without MuJoCo (SKILLSYNTH_WITH_MUJOCO=OFF)");
#endif
  } else if (args.hal == "daq") {
    // The Gifu Hand's comedi boards; opened and checked in start().
    o.daq_hardware = std::make_unique<daq::DaqHardware>(
        config, daq,
        [](const daq::DaqDeviceConfig& device) { return daq::openComediDevice(device.path); });
    hardware_ = o.daq_hardware.get();
  } else if (args.can_sim) {
    o.can_rig = std::make_unique<can::sim::VirtualCanRig>(config, can);
    hardware_ = &o.can_rig->hardware();
  } else {
    o.can_backend = can::CanBackend::openSocketCan(config, can, args.can_interfaces);
    hardware_ = &o.can_backend->hardware();
  }
}

HalBackend::~HalBackend() = default;

const hal::mock::MockHardware* HalBackend::mock() const noexcept {
  return owned_->mock.get();
}

std::string HalBackend::canFaultReport() const {
  if (owned_->can_rig) {
    return owned_->can_rig->backend().faultReport();
  }
  return owned_->can_backend ? owned_->can_backend->faultReport() : std::string();
}

}  // namespace skillsynth::rt::app
