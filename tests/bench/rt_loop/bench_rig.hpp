#pragma once
// A closed loop on the bench plant for the bench tests: the Gifu Hand
// description, the mock HAL, the controller and the free-running executive,
// stepped from the test thread, which plays the comms side of the channels
// (setpoints and commands in, states drained every cycle).

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include "skillsynth/hal/mock/mock_hardware.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/rt/controller.hpp"
#include "skillsynth/rt/cyclic_executive.hpp"

namespace skillsynth::rt::bench {

inline hal::RobotConfig gifuConfig() {
  const char* src = std::getenv("SKILLSYNTH_SOURCE_DIR");
  return hal::loadRobotConfig(std::filesystem::path(src != nullptr ? src : ".") / "config" /
                              "gifu_hand.yaml");
}

/// The bench plant for tests that are not about homing: its counters read
/// the true angle and it says so, so the loop may enable at once.
inline hal::mock::MockOptions referencedMock() {
  hal::mock::MockOptions options;
  options.referenced_at_start = true;
  return options;
}

class BenchRig {
 public:
  static constexpr std::int64_t kStartNs = 1'000'000'000;

  /// `charge_compute_time`: a cycle's real compute time counts against its
  /// period, as on the clock (for the stall and overrun tests, whose late
  /// cycles are real busy waits). Off by default, so a loaded or sanitized host
  /// cannot turn a slow cycle into skipped periods, a stale stream or a stall
  /// FAULT in a test about something else.
  explicit BenchRig(InterpolationMode mode = InterpolationMode::kHold,
                    const hal::RobotConfig& config = gifuConfig(),
                    const hal::mock::MockOptions& mock = referencedMock(),
                    bool charge_compute_time = false)
      : config_(config),
        hardware_(std::make_unique<hal::mock::MockHardware>(config_, mock)),
        hal_(hardware_.get()) {
    init(mode, charge_compute_time);
  }

  /// The same loop over another backend (the CAN drives on a virtual bus),
  /// which must outlive the rig; started here. hardware() is not available.
  BenchRig(InterpolationMode mode, const hal::RobotConfig& config, hal::HardwareInterface& hal)
      : config_(config), hal_(&hal) {
    init(mode, false);
  }

  /// Control time of the next cycle, ns.
  [[nodiscard]] std::int64_t nextCycleNs() const noexcept {
    return executive_->stats().cycles == 0 ? kStartNs
                                           : executive_->stats().last_cycle_ns + config_.period_ns;
  }

  /// Runs one cycle and returns its state sample.
  const StateSample& cycle() {
    executive_->runOnCallingThread(1);
    StateSample s;
    while (channels_->states.tryPop(s)) {
      last_ = s;
    }
    return last_;
  }

  /// Sends a position setpoint stamped with the next cycle's time.
  void send(const hal::JointVector& position_rad, const hal::JointVector& velocity_rad_s = {}) {
    setpoint_.sequence += 1;
    setpoint_.stamp_ns = nextCycleNs();
    setpoint_.mode = SetpointMode::kPosition;
    setpoint_.position_rad = position_rad;
    setpoint_.velocity_rad_s = velocity_rad_s;
    channels_->setpoints.write(setpoint_);
  }

  /// Offers a setpoint as built by the caller (sequence and stamp included).
  void offer(const Setpoint& setpoint) { channels_->setpoints.write(setpoint); }

  /// Ends the loop as the RT thread does: the final safe cycle.
  void finish() { executive_->finishOnCallingThread(); }

  void command(CommandKind kind, std::uint32_t joint_mask = 0) {
    ASSERT_TRUE(channels_->commands.tryPush(Command{kind, ++command_sequence_, joint_mask}));
  }

  /// Runs `seconds` of cycles, sending `reference(t_s)` at 30 Hz (t_s from
  /// the first cycle of this call), calling `each` after every cycle.
  void stream(double seconds,
              const std::function<void(double, hal::JointVector&, hal::JointVector&)>& reference,
              const std::function<void(const StateSample&)>& each = {}) {
    const auto cycles = static_cast<std::int64_t>(seconds * 1e9) / config_.period_ns;
    const std::int64_t t0 = nextCycleNs();
    std::int64_t next_send = t0;
    constexpr std::int64_t kInterval = 33'333'333;  // 30 Hz
    for (std::int64_t k = 0; k < cycles; ++k) {
      const std::int64_t now = nextCycleNs();
      if (now >= next_send) {
        hal::JointVector q{};
        hal::JointVector qd{};
        reference(static_cast<double>(now - t0) * 1e-9, q, qd);
        send(q, qd);
        next_send += kInterval;
      }
      const StateSample& s = cycle();
      if (each) {
        each(s);
      }
    }
  }

  /// Enables and streams a constant `q` until the enable ramp is over and the
  /// loop has settled (`seconds`).
  void enableAt(const hal::JointVector& q, double seconds = 1.5) {
    cycle();  // INIT -> DISABLED on the first valid read
    ASSERT_EQ(last_.state, SafetyState::kDisabled);
    command(CommandKind::kEnable);
    stream(seconds, [&](double, hal::JointVector& p, hal::JointVector&) { p = q; });
    ASSERT_EQ(last_.state, SafetyState::kEnabled) << toString(controller_->status().fault);
  }

  [[nodiscard]] std::size_t joints() const noexcept { return config_.actuators.size(); }
  [[nodiscard]] const hal::RobotConfig& config() const noexcept { return config_; }
  [[nodiscard]] hal::mock::MockHardware& hardware() noexcept { return *hardware_; }
  [[nodiscard]] const Controller& controller() const noexcept { return *controller_; }
  [[nodiscard]] const CyclicExecutive& executive() const noexcept { return *executive_; }
  [[nodiscard]] const StatusSnapshot& status() const noexcept { return controller_->status(); }
  [[nodiscard]] const StateSample& last() const noexcept { return last_; }

 private:
  void init(InterpolationMode mode, bool charge_compute_time) {
    controller_ = std::make_unique<Controller>(config_, ControllerOptions{mode});
    channels_ = std::make_unique<ControllerChannels>();
    ExecutiveOptions options;
    options.mode = ClockMode::kFreeRun;
    options.period_ns = config_.period_ns;
    options.status_every_cycles = 1;
    options.free_run_start_ns = kStartNs;
    options.free_run_overruns = charge_compute_time;
    executive_ = std::make_unique<CyclicExecutive>(*controller_, *hal_, *channels_, options);
    hal_->start();
    setpoint_.joint_count = static_cast<std::uint32_t>(config_.actuators.size());
  }

  hal::RobotConfig config_;
  std::unique_ptr<hal::mock::MockHardware> hardware_;
  hal::HardwareInterface* hal_ = nullptr;
  std::unique_ptr<Controller> controller_;
  std::unique_ptr<ControllerChannels> channels_;
  std::unique_ptr<CyclicExecutive> executive_;
  Setpoint setpoint_{};
  StateSample last_{};
  std::uint64_t command_sequence_ = 0;
};

}  // namespace skillsynth::rt::bench
