#pragma once
// The `can:` section of a robot description: the buses, the CiA 402 drives
// (one per actuator) or the packed hand layout, and the bus-load limit.
// Loaded at start-up (non-RT) by can_config_loader.hpp.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "skillsynth/can/pdo_codec.hpp"

namespace skillsynth::can {

struct CanBusConfig {
  std::string name;       ///< the name drives refer to
  std::string interface;  ///< SocketCAN interface (can0, vcan0)
  double bitrate_bit_s = 1'000'000.0;
  double data_bitrate_bit_s = 0.0;  ///< CAN FD data phase; 0 = classic CAN
  int line = 0;                     ///< where it is described, for messages
};

struct Cia402DriveConfig {
  std::string actuator;
  std::size_t actuator_index = 0;  ///< into RobotConfig::actuators
  std::uint8_t node_id = 0;
  std::size_t bus_index = 0;  ///< into CanConfig::buses
};

struct Cia402Config {
  DriveMode mode = DriveMode::kCyclicSyncTorque;
  /// The controller's own heartbeat: node id and producer time. Each drive
  /// consumes it (object 1016h) and stops when it is absent for
  /// consumer_heartbeat_s, so a dead controller stops the arm.
  std::uint8_t controller_node_id = 127;
  double controller_heartbeat_s = 0.02;
  double consumer_heartbeat_s = 0.05;
  /// The drives' heartbeat (1017h), consumed by the controller.
  double drive_heartbeat_s = 0.1;
  /// A drive whose TPDO1 is missing this many consecutive cycles is a HAL fault.
  unsigned feedback_timeout_cycles = 3;
  double sdo_timeout_s = 0.1;             ///< per expedited SDO answer at start-up
  double state_timeout_s = 0.5;           ///< NMT boot-up and reaching OPERATION ENABLED
  std::vector<Cia402DriveConfig> drives;  ///< in actuator order
};

struct PackedHandConfig {
  std::size_t bus_index = 0;
  std::uint32_t command_base_id = 0;   ///< frame k: joints 4k..4k+3 outputs
  std::uint32_t feedback_base_id = 0;  ///< frame k: joints 4k..4k+3 positions
  std::uint32_t current_base_id = 0;   ///< frame k: currents; 0 = not sent
  double command_scale = 1.0;          ///< output units (DAC volts) per LSB
  double position_scale_rad = 1e-4;    ///< joint rad per LSB
  double current_scale_a = 1e-4;       ///< A per LSB
  unsigned feedback_timeout_cycles = 3;
};

struct CanConfig {
  std::string source_file;
  double max_bus_load = 0.7;
  std::vector<CanBusConfig> buses;
  bool has_cia402 = false;
  Cia402Config cia402;
  bool has_packed = false;
  PackedHandConfig packed;
};

}  // namespace skillsynth::can
