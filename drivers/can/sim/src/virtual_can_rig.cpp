#include "skillsynth/can/sim/virtual_can_rig.hpp"

namespace skillsynth::can::sim {

VirtualCanRig::VirtualCanRig(const hal::RobotConfig& robot, const CanConfig& config) {
  std::vector<std::unique_ptr<CanBus>> controller_ends;
  std::vector<CanBus*> emulator_raw;
  for (std::size_t b = 0; b < config.buses.size(); ++b) {
    networks_.push_back(std::make_unique<VirtualCanNetwork>(config.buses[b].interface));
    controller_ends.push_back(networks_[b]->open(CanBackend::controllerOptions(config, b)));
    emulator_ends_.push_back(networks_[b]->open({}));
    emulator_raw.push_back(emulator_ends_.back().get());
  }
  if (config.has_cia402) {
    drives_ = std::make_unique<DriveEmulator>(robot, config, emulator_raw);
    for (std::size_t b = 0; b < emulator_ends_.size(); ++b) {
      DriveEmulator* d = drives_.get();
      emulator_ends_[b]->setListener([d, b](const CanFrame& f) { d->onFrame(b, f); });
      VirtualCanNetwork* net = networks_[b].get();
      drives_->setBusOffHook(b, [net] { net->injectBusOff(); });
    }
  } else {
    hand_ =
        std::make_unique<PackedHandEmulator>(robot, config, *emulator_raw[config.packed.bus_index]);
    PackedHandEmulator* h = hand_.get();
    emulator_ends_[config.packed.bus_index]->setListener([h](const CanFrame& f) { h->onFrame(f); });
  }
  backend_ = std::make_unique<CanBackend>(robot, config, std::move(controller_ends));
}

hal::mock::MockHardware& VirtualCanRig::plant() noexcept {
  return drives_ ? drives_->plant() : hand_->plant();
}

}  // namespace skillsynth::can::sim
