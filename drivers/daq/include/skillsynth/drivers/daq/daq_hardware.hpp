#pragma once
// The HAL backend of the Gifu Hand's PC: encoder counters, A/D currents and
// D/A voltages on comedi boards, behind hal::HardwareInterface. The same code
// runs on real boards (comedi/) and on scripted fake boards (fake/): the
// backend is chosen by the DeviceOpener.
//
// Per cycle: readFromRt runs one instruction list per board that has inputs
// (counters and A/D in one list when they share a board), writeFromRt one per
// board that has outputs (D/A and the watchdog line). No allocation, no lock.
//
// Faults, per actuator (actuatorFaults): a failed instruction list (every
// actuator with a channel on that board), a saturated A/D reading (code 0 or
// maxdata), a counter that has not changed for safety.stuck_encoder_time_s
// while its D/A drives more than the stuck-encoder current's voltage. Any of
// them latches the safe value onto every D/A output until stop() and makes
// readFromRt return kDeviceError, so the supervisor goes to FAULT in the same
// cycle.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "skillsynth/drivers/daq/board_check.hpp"
#include "skillsynth/drivers/daq/cycle_program.hpp"
#include "skillsynth/drivers/daq/daq_config.hpp"
#include "skillsynth/drivers/daq/daq_device.hpp"
#include "skillsynth/hal/hardware_interface.hpp"
#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::drivers::daq {

/// Per-actuator fault bits.
enum DaqFault : std::uint8_t {
  kDaqFaultNone = 0,
  kDaqFaultInstruction = 1U << 0,   ///< an instruction list on one of its boards failed
  kDaqFaultAdcSaturated = 1U << 1,  ///< its A/D reading is at either end of the range
  kDaqFaultCounterStuck = 1U << 2,  ///< its counter stopped while its motor was driven
};

/// Opens one configured board (comedi: openComediDevice; tests: a fake board).
using DeviceOpener = std::function<std::unique_ptr<DaqDevice>(const DaqDeviceConfig&)>;

/// Where the sampling stamp of a SensorFrame comes from.
class SampleClock {
 public:
  virtual ~SampleClock() = default;
  /// Time of the sample, ns. RT: noexcept, no allocation.
  [[nodiscard]] virtual std::uint64_t nowNs() const noexcept = 0;
};

struct DaqHardwareOptions {
  /// Run the safe lists from a fatal-signal handler (fatal_signal_guard.hpp).
  bool guard_fatal_signals = true;
  /// nullptr: CLOCK_MONOTONIC, read just before the read lists run (real
  /// boards). A bench whose plant runs on simulated time gives its clock, so
  /// that velocities from stamp differences are those of the plant.
  const SampleClock* clock = nullptr;
};

class DaqHardware final : public hal::HardwareInterface {
 public:
  /// Copies the layout; opens nothing yet. Non-RT.
  DaqHardware(const hal::RobotConfig& robot, DaqConfig config, DeviceOpener opener,
              DaqHardwareOptions options = {});
  /// stop().
  ~DaqHardware() override;
  DaqHardware(const DaqHardware&) = delete;
  DaqHardware& operator=(const DaqHardware&) = delete;

  [[nodiscard]] std::size_t actuatorCount() const noexcept override;

  /// Opens every board, checks it against the layout (board_check.hpp),
  /// configures and arms the counters, builds the instruction lists, writes
  /// the safe value to every D/A channel and reads the inputs once. Prints a
  /// warning on stderr when no watchdog line is configured. Non-RT.
  /// @throws DaqStartupError / std::runtime_error naming the board, subdevice
  ///         and channel; the boards opened so far are closed again.
  void start() override;
  /// Writes the safe value to every D/A channel (retried once per board),
  /// drops the watchdog line and closes the boards. Non-RT, after the loop
  /// stopped calling read/write.
  void stop() noexcept override;

  [[nodiscard]] hal::HalStatus readFromRt(hal::SensorFrame& frame) noexcept override;
  /// Converts the volts of `frame` to D/A codes with the boards' range tables
  /// (the safe value while a fault is latched), toggles the watchdog line.
  [[nodiscard]] hal::HalStatus writeFromRt(const hal::OutputFrame& frame) noexcept override;

  // ---- any thread
  /// DaqFault bits of actuator `a` since start().
  [[nodiscard]] std::uint8_t actuatorFaults(std::size_t a) const noexcept;
  /// True once a fault has latched the safe output.
  [[nodiscard]] bool safeOutputLatched() const noexcept;
  /// What start() warned about (also printed on stderr).
  [[nodiscard]] const std::vector<std::string>& startupWarnings() const noexcept {
    return warnings_;
  }
  /// The instruction lists (after start()), for inspection.
  [[nodiscard]] const CycleProgram* program() const noexcept { return program_.get(); }
  /// The ranges the boards reported (after start()).
  [[nodiscard]] const BoardRanges& ranges() const noexcept { return ranges_; }

 private:
  void latch(std::size_t a, std::uint8_t bits) noexcept;
  void markDevice(std::size_t device) noexcept;
  void writeSafe(std::size_t device) noexcept;
  void closeAll() noexcept;

  hal::RobotConfig robot_;
  DaqConfig config_;
  DeviceOpener opener_;
  DaqHardwareOptions options_;
  std::size_t count_ = 0;
  std::vector<std::unique_ptr<DaqDevice>> devices_;
  std::unique_ptr<CycleProgram> program_;
  BoardRanges ranges_{};
  std::vector<std::string> warnings_;
  std::atomic<bool> started_{false};

  // RT state.
  hal::PerJoint<std::uint32_t> safe_codes_{};
  hal::PerJoint<double> stuck_v_{};  // |D/A volts| above which a still counter is stuck
  hal::PerJoint<double> written_v_{};
  hal::PerJoint<std::uint32_t> last_counts_{};
  hal::PerJoint<std::uint32_t> still_cycles_{};
  std::uint32_t stuck_cycles_ = 0;
  bool watchdog_level_ = false;
  bool have_last_counts_ = false;
  std::array<bool, kMaxDaqDevices> device_failed_{};
  hal::PerJoint<std::atomic<std::uint8_t>> faults_{};
  std::atomic<bool> latched_{false};
};

}  // namespace skillsynth::drivers::daq
