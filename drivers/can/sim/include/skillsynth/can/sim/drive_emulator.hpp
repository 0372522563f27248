#pragma once
// CiA 402 joint drives emulated on the bench plant (hal/mock): one node per
// actuator of the robot's `can.cia402` section, on the buses it names. Each
// node boots on NMT reset, answers expedited SDO (emulator_object_dictionary),
// follows the CiA 402 state machine from the RPDO1 controlword, applies the
// target torque on SYNC and answers it with TPDO1, produces its heartbeat,
// consumes the controller's heartbeat and quick-stops when it is lost, and
// takes injected faults: TPDOs dropped, an EMCY (the node then goes to FAULT),
// bus-off. Homing mode (6060h = 6): on the rising edge of controlword bit 4
// in OPERATION ENABLED, methods 35/37 make the current position read the
// home offset (607Ch) and set statusword bits 10 and 12 (target reached,
// homing attained); any other method sets bit 13 (homing error): the plant
// has no switches or index pulses to home on.
//
// Time: every SYNC on the first bus advances the plant one robot period and
// the emulator's clock with it; advanceTime() moves the clock without SYNC
// (a controller that died sends none). On SocketCAN the tool drives it from
// CLOCK_MONOTONIC. One thread; the plant's ground truth is readable anywhere.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "skillsynth/can/can_bus.hpp"
#include "skillsynth/can/can_config.hpp"
#include "skillsynth/can/cia402.hpp"
#include "skillsynth/can/sim/emulator_object_dictionary.hpp"
#include "skillsynth/hal/joint_types.hpp"
#include "skillsynth/hal/mock/mock_hardware.hpp"
#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::can::sim {

struct EmulatorCounters {
  std::uint64_t syncs = 0;
  std::uint64_t tpdos_sent = 0;
  std::uint64_t rpdos_taken = 0;
  std::uint64_t sdo_answers = 0;
  std::uint64_t sdo_aborts = 0;
  std::uint64_t emcys_sent = 0;
  std::uint64_t heartbeat_losses = 0;  ///< consumer heartbeat expiries
};

class DriveEmulator {
 public:
  /// `buses[i]` is the emulator's endpoint on config.buses[i]. Non-RT.
  DriveEmulator(const hal::RobotConfig& robot, const CanConfig& config, std::vector<CanBus*> buses);

  /// false: SYNC no longer moves the clock; the owner calls advanceTime()
  /// with real elapsed time (the tool on SocketCAN). Non-RT, before traffic.
  void setSyncClock(bool on) noexcept { sync_clock_ = on; }

  /// Processes one frame received on bus `bus` (the virtual bus's listener
  /// calls this; poll() calls it for queued frames).
  void onFrame(std::size_t bus, const CanFrame& frame) noexcept;
  /// Drains every bus once.
  void poll() noexcept;
  /// Moves the emulator's clock (heartbeat production and consumption).
  void advanceTime(std::int64_t dt_ns) noexcept;
  [[nodiscard]] std::int64_t nowNs() const noexcept { return now_ns_; }

  // ---- Fault injection.
  /// Node of `actuator` stops sending TPDO1 (on = true) or resumes.
  void dropTpdos(std::size_t actuator, bool on) noexcept;
  /// Node of `actuator` signals an EMCY with `error_code` and enters FAULT.
  void injectEmergency(std::size_t actuator, std::uint16_t error_code) noexcept;
  /// Bus `bus` goes bus-off: the nodes on it fall silent; `hook` (set for a
  /// virtual bus) makes the bus itself bus-off so every endpoint sees it.
  void injectBusOff(std::size_t bus) noexcept;
  void setBusOffHook(std::size_t bus, std::function<void()> hook);

  // ---- Inspection.
  [[nodiscard]] cia402::DriveState driveState(std::size_t actuator) const noexcept;
  [[nodiscard]] const EmulatorObjects& objects(std::size_t actuator) const noexcept;
  [[nodiscard]] const EmulatorCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] hal::mock::MockHardware& plant() noexcept { return *plant_; }
  [[nodiscard]] std::size_t nodeCount() const noexcept { return nodes_.size(); }

 private:
  enum class Nmt : std::uint8_t { kOff, kPreOperational, kOperational, kStopped };
  struct Node {
    std::uint8_t id = 0;
    std::size_t bus = 0;
    Nmt nmt = Nmt::kOff;
    cia402::DriveStateMachine machine;
    EmulatorObjects od;
    std::int32_t target = 0;  // per mille, latched from RPDO1
    bool drop_tpdo = false;
    std::int64_t next_heartbeat_ns = 0;
    std::uint32_t position_offset_counts = 0;  // set by homing, added to 6064h
    bool homing_start_high = false;            // controlword bit 4 last time
    bool homing_attained = false;
    bool homing_error = false;
  };

  void applyControlword(Node& n, std::size_t actuator, std::uint16_t controlword) noexcept;

  void send(std::size_t bus, const CanFrame& frame) noexcept;
  void onSync(std::size_t bus) noexcept;
  void onSdo(Node& n, const cia301::SdoMessage& m) noexcept;
  void resetNode(Node& n) noexcept;
  void produceHeartbeats() noexcept;
  void checkConsumers() noexcept;
  [[nodiscard]] std::uint16_t statuswordOf(const Node& n) const noexcept;

  std::vector<CanBus*> buses_;
  std::vector<bool> bus_silent_;
  std::vector<std::function<void()>> bus_off_hooks_;
  std::vector<Node> nodes_;
  std::unique_ptr<hal::mock::MockHardware> plant_;
  hal::SensorFrame sensors_{};
  hal::OutputFrame outputs_{};
  std::int64_t period_ns_ = 0;
  std::int64_t now_ns_ = 0;
  std::int64_t last_controller_heartbeat_ns_ = -1;  // -1: none seen yet (consumer not armed)
  bool heartbeat_lost_ = false;
  bool sync_clock_ = true;
  EmulatorCounters counters_;
};

}  // namespace skillsynth::can::sim
