#pragma once
// The CAN HAL of one robot: its bus endpoints and the backend the `can:`
// section asks for (CiA 402 drives or the packed hand), owned together.
// Non-RT construction; the RT loop uses hardware().

#include <memory>
#include <string>
#include <vector>

#include "skillsynth/can/can_bus.hpp"
#include "skillsynth/can/can_config.hpp"
#include "skillsynth/can/cia402_hardware.hpp"
#include "skillsynth/can/packed_hand_hardware.hpp"
#include "skillsynth/hal/hardware_interface.hpp"
#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::can {

class CanBackend {
 public:
  /// Over `buses` (one per config.buses entry, in order).
  CanBackend(const hal::RobotConfig& robot, const CanConfig& config,
             std::vector<std::unique_ptr<CanBus>> buses);

  /// Opens one SocketCAN raw socket per configured bus (interface names from
  /// the config, or `interfaces` when not empty, in bus order) with filters
  /// for the identifiers the backend consumes. Throws std::runtime_error
  /// naming the interface when one cannot be opened.
  [[nodiscard]] static std::unique_ptr<CanBackend> openSocketCan(
      const hal::RobotConfig& robot, const CanConfig& config,
      const std::vector<std::string>& interfaces = {});

  /// The receive filters of the controller's endpoint on bus `bus`.
  [[nodiscard]] static CanBusOptions controllerOptions(const CanConfig& config, std::size_t bus);

  [[nodiscard]] hal::HardwareInterface& hardware() noexcept;
  [[nodiscard]] Cia402Hardware* cia402() noexcept { return cia402_.get(); }
  [[nodiscard]] PackedHandHardware* packed() noexcept { return packed_.get(); }
  /// Which drive or frame faulted and why; empty when none did. Non-RT.
  [[nodiscard]] std::string faultReport() const;

 private:
  std::vector<std::unique_ptr<CanBus>> buses_;
  std::unique_ptr<Cia402Hardware> cia402_;
  std::unique_ptr<PackedHandHardware> packed_;
};

}  // namespace skillsynth::can
