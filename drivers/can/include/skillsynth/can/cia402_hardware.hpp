#pragma once
// HardwareInterface over CiA 402 joint drives on one or more CAN buses.
//
// start() (non-RT): per drive NMT reset node and wait for the boot-up
// message, expedited SDO writes of mode of operation (6060h = 10, CST), the
// fixed PDO mapping (pdo_codec.hpp), the drive's heartbeat (1017h), its
// consumer heartbeat of the controller (1016h) with quick stop as the abort
// connection reaction (6007h = 3), NMT start, then SYNC + RPDO1 cycles walking
// the CiA 402 state machine to OPERATION ENABLED from the statusword; any
// step that times out throws naming the node, actuator and state it stuck in.
// A joint with homing.method drive is homed by its drive in between: homing
// method (6098h) and home offset (607Ch, from drive_offset_rad) by SDO, mode
// 6, then in OPERATION ENABLED controlword bit 4 until the statusword shows
// homing attained (bit 12) with target reached (bit 10), then mode 10; a
// homing error (bit 13) or a timeout throws naming the joint and the
// statusword. Such a joint is referenced from the first read on
// (referencedAtStart): start() does not return without its homing.
//
// Every cycle (RT): readFromRt drains every bus once (TPDO1, EMCY, heartbeat,
// error frames) into the frame; writeFromRt sends one RPDO1 per drive, SYNC on
// every bus, and the controller heartbeat every controller_heartbeat_s. A
// missing TPDO1 for feedback_timeout_cycles, an EMCY, a drive in FAULT, a
// drive leaving operational or a bus-off is a HAL fault: the read returns
// kTimeout/kDeviceError (the supervisor goes to FAULT), the backend latches
// it and commands quick stop (controlword 0x02, zero torque) to every drive
// from that cycle on, until the next start(). Fixed memory: nothing is
// allocated after the constructor.
//
// Raw units in the SensorFrame: encoder_counts = 6064h position actual (as
// uint32), adc_codes = 6078h current actual + 32768 (offset binary, see
// config/ur5.yaml); OutputFrame.output = 6071h target torque, per mille.
// Stamps are the SYNC grid (start + n * period): the drives sample on SYNC.

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "skillsynth/can/can_bus.hpp"
#include "skillsynth/can/can_config.hpp"
#include "skillsynth/can/drive_status.hpp"
#include "skillsynth/hal/hardware_interface.hpp"
#include "skillsynth/hal/joint_types.hpp"
#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::can {

class Cia402Hardware final : public hal::HardwareInterface {
 public:
  /// `buses[i]` is the endpoint of config.buses[i]; they must outlive this.
  /// Throws std::invalid_argument when the sizes disagree.
  Cia402Hardware(const hal::RobotConfig& robot, const CanConfig& config,
                 std::vector<CanBus*> buses);

  [[nodiscard]] std::size_t actuatorCount() const noexcept override { return count_; }
  /// True for the joints their drive homes in start() (homing.method drive).
  [[nodiscard]] bool referencedAtStart(std::size_t actuator) const noexcept override {
    return actuator < count_ && drives_[actuator].drive_homing;
  }
  void start() override;
  void stop() noexcept override;
  [[nodiscard]] hal::HalStatus readFromRt(hal::SensorFrame& frame) noexcept override;
  [[nodiscard]] hal::HalStatus writeFromRt(const hal::OutputFrame& frame) noexcept override;

  /// Per-drive status after the last read. RT thread, or any thread once the loop stopped.
  [[nodiscard]] const DriveStatus& driveStatus(std::size_t actuator) const noexcept {
    return drives_[actuator].status;
  }
  /// The first drive that faulted, or -1.
  [[nodiscard]] int faultedActuator() const noexcept { return faulted_; }
  /// Every faulted drive described (non-RT).
  [[nodiscard]] std::string faultReport() const;
  /// Bus frames the kernel (or the virtual bus) dropped, summed over buses.
  [[nodiscard]] std::uint64_t droppedFrames() const noexcept;

 private:
  struct Drive {
    std::uint8_t node = 0;
    std::size_t bus = 0;
    std::string actuator;
    DriveStatus status;
    bool fresh = false;  // a TPDO1 arrived since the last read
    std::int32_t position_counts = 0;
    std::int16_t current_per_mille = 0;
    bool fault_reset_high = false;
    bool drive_homing = false;  // homing.method drive: homed by the drive in start()
    std::int8_t homing_method = 0;
    std::int32_t home_offset_counts = 0;
    bool homing_start = false;  // controlword bit 4 in the start-up cycles
    // start-up only
    bool booted = false;
    bool sdo_answered = false;
    std::uint32_t sdo_abort = 0;
    bool sdo_aborted = false;
  };

  void handleFrame(std::size_t bus, const CanFrame& frame) noexcept;
  void drainAll() noexcept;
  void trip(std::size_t actuator, DriveFault fault) noexcept;
  [[nodiscard]] hal::HalStatus sendCycle(const hal::OutputFrame* outputs, bool enable) noexcept;
  // start-up helpers (non-RT, may throw)
  void sendOrThrow(std::size_t bus, const CanFrame& frame, const char* what);
  bool pumpUntil(double timeout_s, const std::function<bool()>& done);
  void sdoWrite(Drive& d, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                std::uint8_t size);
  void configureDrive(Drive& d);
  void enableAll();
  void homeDrives();

  std::size_t count_ = 0;
  CanConfig config_;
  std::vector<CanBus*> buses_;
  std::array<Drive, hal::kMaxJoints> drives_{};
  std::vector<bool> bus_off_;
  std::vector<std::uint64_t> dropped_seen_;
  std::int64_t period_ns_ = 0;
  std::uint32_t heartbeat_every_ = 1;
  std::uint64_t cycles_ = 0;
  std::uint64_t syncs_sent_ = 0;
  std::int64_t stamp_origin_ns_ = 0;
  bool started_ = false;
  bool tripped_ = false;
  bool send_failed_ = false;
  int faulted_ = -1;
};

}  // namespace skillsynth::can
