#pragma once
// A robot's whole CAN set-up in one process: a virtual bus per configured
// bus, the controller's CanBackend on one endpoint of each, and the emulated
// drives (or hand) on another, answering inside the controller's sends. What
// bench tests, benchmarks and `skillsynth-rt --hal can --can-sim` run.

#include <memory>
#include <vector>

#include "skillsynth/can/can_backend.hpp"
#include "skillsynth/can/can_config.hpp"
#include "skillsynth/can/sim/drive_emulator.hpp"
#include "skillsynth/can/sim/packed_hand_emulator.hpp"
#include "skillsynth/can/virtual/virtual_can_network.hpp"
#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::can::sim {

class VirtualCanRig {
 public:
  VirtualCanRig(const hal::RobotConfig& robot, const CanConfig& config);

  [[nodiscard]] CanBackend& backend() noexcept { return *backend_; }
  [[nodiscard]] hal::HardwareInterface& hardware() noexcept { return backend_->hardware(); }
  /// The emulated CiA 402 drives (nullptr for a packed hand) and hand.
  [[nodiscard]] DriveEmulator* drives() noexcept { return drives_.get(); }
  [[nodiscard]] PackedHandEmulator* hand() noexcept { return hand_.get(); }
  [[nodiscard]] VirtualCanNetwork& network(std::size_t bus) noexcept { return *networks_[bus]; }
  /// Emulated plant (ground truth), whichever emulator runs.
  [[nodiscard]] hal::mock::MockHardware& plant() noexcept;

 private:
  std::vector<std::unique_ptr<VirtualCanNetwork>> networks_;
  std::vector<std::unique_ptr<VirtualCanEndpoint>> emulator_ends_;
  std::unique_ptr<DriveEmulator> drives_;
  std::unique_ptr<PackedHandEmulator> hand_;
  std::unique_ptr<CanBackend> backend_;
};

}  // namespace skillsynth::can::sim
