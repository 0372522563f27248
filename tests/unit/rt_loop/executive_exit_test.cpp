// The executive's edges (issue 8): the final safe cycle on every way the loop
// ends, one long stall as a FAULT, a bounded command intake per cycle, and a
// failed sleep reported instead of ignored.
#include <gtest/gtest.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <thread>

#include "skillsynth/hal/mock/mock_hardware.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/rt/cyclic_executive.hpp"

namespace skillsynth::rt {
namespace {

hal::RobotConfig gifu() {
  const char* src = std::getenv("SKILLSYNTH_SOURCE_DIR");
  return hal::loadRobotConfig(std::filesystem::path(src != nullptr ? src : ".") / "config" /
                              "gifu_hand.yaml");
}

constexpr double kSafe = 0.125;  // a backend whose safe output is not zero

struct Rig {
  explicit Rig(ClockMode mode) : config(gifu()) {
    hal::mock::MockOptions mock_options;
    mock_options.referenced_at_start = true;  // not about homing (rt_homing_test is)
    for (std::size_t i = 0; i < config.actuators.size(); ++i) {
      mock_options.safe_output[i] = kSafe;
    }
    hardware = std::make_unique<hal::mock::MockHardware>(config, mock_options);
    controller = std::make_unique<Controller>(config, ControllerOptions{});
    channels = std::make_unique<ControllerChannels>();
    ExecutiveOptions options;
    options.mode = mode;
    options.period_ns = config.period_ns;
    options.free_run_start_ns = 1'000'000'000;
    options.status_every_cycles = 1;
    options.rt_thread_setup = false;
    options.control_time = ControlTime::kDeadline;
    executive = std::make_unique<CyclicExecutive>(*controller, *hardware, *channels, options);
    hardware->start();
  }

  // Enables and streams a target 0.2 rad away, so outputs are far from safe.
  void enableAndDrive(int cycles) {
    executive->runOnCallingThread(1);
    ASSERT_TRUE(channels->commands.tryPush(Command{CommandKind::kEnable, 1}));
    Setpoint sp;
    sp.joint_count = static_cast<std::uint32_t>(config.actuators.size());
    for (int k = 0; k < cycles; ++k) {
      sp.sequence = static_cast<std::uint64_t>(k) + 1;
      sp.stamp_ns = 1'000'000'000 + k * config.period_ns;
      for (std::uint32_t i = 0; i < sp.joint_count; ++i) {
        sp.position_rad[i] = 0.2;
      }
      channels->setpoints.write(sp);
      executive->runOnCallingThread(1);
    }
  }

  [[nodiscard]] bool outputsAtSafe() const {
    for (std::size_t i = 0; i < config.actuators.size(); ++i) {
      if (hardware->appliedOutput(i) != kSafe) {
        return false;
      }
    }
    return true;
  }

  hal::RobotConfig config;
  std::unique_ptr<hal::mock::MockHardware> hardware;
  std::unique_ptr<Controller> controller;
  std::unique_ptr<ControllerChannels> channels;
  std::unique_ptr<CyclicExecutive> executive;
};

TEST(ExecutiveExit, TheLastWriteOfAFreeRunIsTheBackendsSafeOutput) {
  Rig rig(ClockMode::kFreeRun);
  rig.enableAndDrive(100);
  ASSERT_EQ(rig.controller->status().state, SafetyState::kEnabled);
  ASSERT_FALSE(rig.outputsAtSafe()) << "the test drives the joints: outputs must be active";
  rig.executive->finishOnCallingThread();
  EXPECT_TRUE(rig.executive->stats().final_safe_cycle);
  EXPECT_TRUE(rig.outputsAtSafe());
}

TEST(ExecutiveExit, DisabledOutputsAreTheBackendsSafeOutputNotZero) {
  Rig rig(ClockMode::kFreeRun);
  rig.executive->runOnCallingThread(3);
  ASSERT_EQ(rig.controller->status().state, SafetyState::kDisabled);
  EXPECT_TRUE(rig.outputsAtSafe());
  EXPECT_EQ(rig.executive->lastOutputs().output[0], kSafe);
}

TEST(ExecutiveExit, StoppingTheRtThreadWritesTheSafeOutputOnIt) {
  Rig rig(ClockMode::kRealTime);
  Setpoint sp;
  sp.joint_count = static_cast<std::uint32_t>(rig.config.actuators.size());
  rig.executive->start(true);
  // Enable once DISABLED, then keep a far target so the outputs are active.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  bool enabled_and_active = false;
  std::uint64_t seq = 0;
  while (std::chrono::steady_clock::now() < give_up && !enabled_and_active) {
    StatusSnapshot st;
    if (rig.channels->status.read(st) && st.state == SafetyState::kDisabled) {
      (void)rig.channels->commands.tryPush(Command{CommandKind::kEnable, 1});
    }
    sp.sequence = ++seq;
    sp.stamp_ns = static_cast<std::int64_t>(seq) * 1'000'000;
    for (std::uint32_t i = 0; i < sp.joint_count; ++i) {
      sp.position_rad[i] = 0.2;
    }
    rig.channels->setpoints.write(sp);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    enabled_and_active = st.state == SafetyState::kEnabled && !rig.outputsAtSafe();
  }
  ASSERT_TRUE(enabled_and_active) << "the loop never drove the plant";
  rig.executive->stop();
  EXPECT_TRUE(rig.executive->stats().final_safe_cycle);
  EXPECT_TRUE(rig.outputsAtSafe()) << "the last output stayed on the actuators";
}

TEST(ExecutiveExit, OneLongStallIsAFaultNotOneOverrun) {
  Rig rig(ClockMode::kFreeRun);
  rig.enableAndDrive(50);
  ASSERT_EQ(rig.controller->status().state, SafetyState::kEnabled);
  // A freeze of twice the stall budget inside one read (100 ms or more):
  // the old code saw one overrun, and the next cycle on time reset the count.
  const auto freeze_ns = static_cast<std::int64_t>(2.0 * rig.config.safety.stall_fault_s * 1e9);
  // Free run charges real compute time, so a loaded or sanitized host may add
  // short overruns of its own: the checks are on the frozen cycle's share.
  const std::uint64_t overruns_before = rig.executive->stats().overruns;
  rig.hardware->injectLateCycle(freeze_ns);
  rig.executive->runOnCallingThread(5);  // the stalled cycle, then cycles on time
  EXPECT_GE(rig.executive->stats().overruns, overruns_before + 1);
  EXPECT_GE(rig.executive->stats().skipped_periods,
            static_cast<std::uint64_t>(freeze_ns / rig.config.period_ns) - 1);
  EXPECT_EQ(rig.controller->status().state, SafetyState::kFault);
  EXPECT_EQ(rig.controller->status().fault, FaultCode::kStall);
  EXPECT_TRUE(rig.outputsAtSafe());
}

TEST(ExecutiveExit, AtMostAFewCommandsAreTakenPerCycle) {
  Rig rig(ClockMode::kFreeRun);
  for (int k = 0; k < 12; ++k) {
    ASSERT_TRUE(rig.channels->commands.tryPush(Command{CommandKind::kHold, 1}));
  }
  rig.executive->runOnCallingThread(1);
  EXPECT_EQ(rig.executive->stats().commands_applied, kMaxCommandsPerCycle);
  rig.executive->runOnCallingThread(2);
  EXPECT_EQ(rig.executive->stats().commands_applied, 3 * kMaxCommandsPerCycle);
}

TEST(ExecutiveExit, ASleepThatFailsIsReportedNotIgnored) {
  EXPECT_EQ(sleepUntilNs(-1), EINVAL);  // a deadline clock_nanosleep cannot take
  EXPECT_EQ(sleepUntilNs(0), 0);        // long past: returns at once, no error
}

}  // namespace
}  // namespace skillsynth::rt
