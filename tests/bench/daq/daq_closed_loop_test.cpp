// The whole loop through the DAQ driver: controller -> DaqHardware -> fake
// boards -> the bench plant (hal/mock) -> fake boards -> DaqHardware ->
// controller. The D/A codes the driver writes are turned back into volts with
// the board's range and drive the plant; the plant's encoder counts and A/D
// codes become the boards' inputs. A step on every Gifu joint settles as it
// does on the mock alone, and a counter that stops while its motor is driven
// ends in FAULT with every output at the safe value.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "../../support/daq_plant_boards.hpp"
#include "../../support/without_homing.hpp"
#include "skillsynth/drivers/daq/daq_config_loader.hpp"
#include "skillsynth/drivers/daq/daq_hardware.hpp"
#include "skillsynth/drivers/daq/fake/fake_layout.hpp"
#include "skillsynth/hal/mock/mock_hardware.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/rt/controller.hpp"
#include "skillsynth/rt/cyclic_executive.hpp"

namespace skillsynth::drivers::daq {
namespace {

// The DAQ loop, not homing (rt_homing_test homes the mock): the plant behind
// the fake boards starts at the counters' zero, so the joints trust them.
hal::RobotConfig gifuRobot() {
  const char* src = std::getenv("SKILLSYNTH_SOURCE_DIR");
  return test::withoutHoming(hal::loadRobotConfig(
      std::filesystem::path(src != nullptr ? src : ".") / "config" / "gifu_hand.yaml"));
}

class DaqLoopRig {
 public:
  static constexpr std::int64_t kStartNs = 1'000'000'000;

  DaqLoopRig()
      : rig_(gifuRobot()),
        controller_(std::make_unique<rt::Controller>(rig_.robot(), rt::ControllerOptions{})),
        channels_(std::make_unique<rt::ControllerChannels>()) {
    rig_.hw().start();
    rt::ExecutiveOptions options;
    options.mode = rt::ClockMode::kFreeRun;
    options.period_ns = rig_.robot().period_ns;
    options.status_every_cycles = 1;
    options.free_run_start_ns = kStartNs;
    // Simulated time alone: a loaded host must not turn a slow cycle into
    // skipped periods, which moved the stuck-counter timing under load.
    options.free_run_overruns = false;
    executive_ =
        std::make_unique<rt::CyclicExecutive>(*controller_, rig_.hw(), *channels_, options);
  }

  void cycles(int n, const hal::JointVector& target) {
    for (int k = 0; k < n; ++k) {
      if (k % 16 == 0) {  // a 30 Hz-ish stream
        setpoint_.sequence += 1;
        setpoint_.stamp_ns = nextCycleNs();
        setpoint_.mode = rt::SetpointMode::kPosition;
        setpoint_.joint_count = static_cast<std::uint32_t>(rig_.robot().actuators.size());
        setpoint_.position_rad = target;
        channels_->setpoints.write(setpoint_);
      }
      executive_->runOnCallingThread(1);
      rt::StateSample s;
      while (channels_->states.tryPop(s)) {
        last_ = s;
      }
    }
  }
  void command(rt::CommandKind kind) {
    ASSERT_TRUE(channels_->commands.tryPush(rt::Command{kind, ++command_sequence_}));
  }
  [[nodiscard]] std::int64_t nextCycleNs() const {
    return executive_->stats().cycles == 0
               ? kStartNs
               : executive_->stats().last_cycle_ns + rig_.robot().period_ns;
  }

  const hal::RobotConfig& robot() const { return rig_.robot(); }
  const DaqConfig& config() const { return rig_.config(); }
  fake::FakeBoard& board(std::size_t d) { return rig_.board(d); }
  hal::mock::MockHardware& plant() { return rig_.plant(); }
  DaqHardware& hw() { return rig_.hw(); }
  const rt::StateSample& last() const { return last_; }
  const rt::StatusSnapshot& status() const { return controller_->status(); }
  [[nodiscard]] std::size_t plantSteps() const { return rig_.plantSteps(); }

 private:
  test::DaqPlantBoards rig_;
  std::unique_ptr<rt::Controller> controller_;
  std::unique_ptr<rt::ControllerChannels> channels_;
  std::unique_ptr<rt::CyclicExecutive> executive_;
  rt::Setpoint setpoint_{};
  rt::StateSample last_{};
  std::uint64_t command_sequence_ = 0;
};

TEST(DaqClosedLoop, StepOnEveryJointSettlesThroughTheDriver) {
  DaqLoopRig rig;
  const std::size_t n = rig.robot().actuators.size();
  hal::JointVector q{};
  rig.cycles(1, q);
  ASSERT_EQ(rig.last().state, rt::SafetyState::kDisabled);
  rig.command(rt::CommandKind::kEnable);
  rig.cycles(750, q);  // 1.5 s: past the enable ramp
  ASSERT_EQ(rig.last().state, rt::SafetyState::kEnabled);

  constexpr double kStepRad = 0.2;
  for (std::size_t a = 0; a < n; ++a) {
    q[a] = kStepRad;
  }
  // The RT side's reference limiter turns the step into a bounded move, so
  // the D/A sees what the PD asks while tracking it: every cycle's voltage on
  // the board must be the controller's current command through the output
  // mapping (units_per_amp), to one D/A step, and the move must drive it hard.
  const double units_per_amp = rig.robot().actuators[5].output.units_per_amp;
  const double lsb_v = 20.0 / 65535.0;
  double peak_v = 0.0;
  double worst_mismatch_v = 0.0;
  for (int k = 0; k < 500; ++k) {  // 1 s
    rig.cycles(1, q);
    const ChannelRef& d = rig.config().dac[5];
    const double v =
        toPhysical(rig.hw().ranges().dac[5], rig.board(d.device).output(d.subdevice, d.channel));
    const double want_v = std::clamp(rig.last().command_a[5] * units_per_amp, -10.0, 10.0);
    worst_mismatch_v = std::max(worst_mismatch_v, std::abs(v - want_v));
    peak_v = std::max(peak_v, v);
  }
  EXPECT_EQ(rig.last().state, rt::SafetyState::kEnabled)
      << rt::toString(rig.status().fault) << " joint " << rig.status().fault_joint << " daq "
      << int{rig.hw().actuatorFaults(rig.status().fault_joint)};
  EXPECT_LE(worst_mismatch_v, 1.5 * lsb_v);
  // Accelerating the link at the limiter's a_max = 600 rad/s^2 takes
  // J a / K_t = 5.2e-4 * 600 / 0.8 = 0.39 A, 7.8 V before friction: well
  // above what holding still needs (~0 V).
  EXPECT_GT(peak_v, 3.0);
  for (std::size_t a = 0; a < n; ++a) {
    EXPECT_NEAR(rig.plant().truePositionRad(a), kStepRad, 0.005) << rig.robot().actuators[a].name;
    EXPECT_EQ(rig.hw().actuatorFaults(a), kDaqFaultNone) << a;
  }
  EXPECT_GE(rig.plantSteps(), 1250U);
}

TEST(DaqClosedLoop, StuckCounterWhileDrivenEndsInFaultWithSafeOutputs) {
  DaqLoopRig rig;
  hal::JointVector q{};
  rig.cycles(1, q);
  rig.command(rt::CommandKind::kEnable);
  rig.cycles(750, q);
  ASSERT_EQ(rig.last().state, rt::SafetyState::kEnabled);
  rig.plant().injectStuckEncoder(6);
  for (std::size_t a = 0; a < rig.robot().actuators.size(); ++a) {
    q[a] = 0.3;  // kp * 0.3 = 0.48 A: driven well past the stuck threshold
  }
  rig.cycles(250, q);  // 0.5 s, more than the 0.2 s stuck time
  EXPECT_EQ(rig.last().state, rt::SafetyState::kFault);
  EXPECT_TRUE(rig.hw().safeOutputLatched());
  EXPECT_NE(rig.hw().actuatorFaults(6) & kDaqFaultCounterStuck, 0U);
  for (std::size_t a = 0; a < rig.robot().actuators.size(); ++a) {
    const ChannelRef& d = rig.config().dac[a];
    EXPECT_EQ(rig.board(d.device).output(d.subdevice, d.channel), 32768U) << a;
  }
}

}  // namespace
}  // namespace skillsynth::drivers::daq
