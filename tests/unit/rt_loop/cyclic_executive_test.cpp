// The cyclic executive's bookkeeping: deadlines and skipped periods, state
// ring drops, status snapshots, HAL errors, the start-up handshake. Counts
// and simulated times only: no assertion on how long anything took.

#include "skillsynth/rt/cyclic_executive.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

#include "skillsynth/hal/mock/mock_hardware.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"

namespace skillsynth::rt {
namespace {

hal::RobotConfig gifu() {
  const char* src = std::getenv("SKILLSYNTH_SOURCE_DIR");
  return hal::loadRobotConfig(std::filesystem::path(src != nullptr ? src : ".") / "config" /
                              "gifu_hand.yaml");
}

/// A HAL that answers every read and fails every write after `fail_after` writes.
class FailingWriteHal final : public hal::HardwareInterface {
 public:
  FailingWriteHal(std::size_t count, int fail_after) : count_(count), fail_after_(fail_after) {}
  [[nodiscard]] std::size_t actuatorCount() const noexcept override { return count_; }
  void start() override {}
  void stop() noexcept override {}
  [[nodiscard]] hal::HalStatus readFromRt(hal::SensorFrame& frame) noexcept override {
    frame.actuator_count = count_;
    for (std::size_t i = 0; i < count_; ++i) {
      frame.adc_codes[i] = 1 << 15;  // mid-scale of a 16-bit converter: 0 A, not saturated
    }
    return hal::HalStatus::kOk;
  }
  [[nodiscard]] hal::HalStatus writeFromRt(const hal::OutputFrame&) noexcept override {
    return ++writes_ > fail_after_ ? hal::HalStatus::kDeviceError : hal::HalStatus::kOk;
  }

 private:
  std::size_t count_;
  int fail_after_;
  int writes_ = 0;
};

struct Loop {
  explicit Loop(ExecutiveOptions options = {}) : config(gifu()) {
    hal::mock::MockOptions mock_options;
    mock_options.referenced_at_start = true;  // not about homing (rt_homing_test is)
    hardware = std::make_unique<hal::mock::MockHardware>(config, mock_options);
    controller = std::make_unique<Controller>(config, ControllerOptions{});
    channels = std::make_unique<ControllerChannels>();
    options.period_ns = config.period_ns;
    executive = std::make_unique<CyclicExecutive>(*controller, *hardware, *channels, options);
    hardware->start();
  }
  static ExecutiveOptions freeRun() {
    ExecutiveOptions o;
    o.mode = ClockMode::kFreeRun;
    o.free_run_start_ns = 5'000'000'000;
    return o;
  }
  hal::RobotConfig config;
  std::unique_ptr<hal::mock::MockHardware> hardware;
  std::unique_ptr<Controller> controller;
  std::unique_ptr<ControllerChannels> channels;
  std::unique_ptr<CyclicExecutive> executive;
};

TEST(CyclicExecutive, FreeRunTimeAdvancesOnePeriodPerCycle) {
  // Simulated time alone: on a loaded or sanitized host a cycle may take more
  // than a period of real time (ALateCycleIsAnOverrun... covers that case).
  ExecutiveOptions o = Loop::freeRun();
  o.free_run_overruns = false;
  Loop loop(o);
  loop.executive->runOnCallingThread(10);
  const ExecutiveStats& s = loop.executive->stats();
  EXPECT_EQ(s.cycles, 10U);
  EXPECT_EQ(s.first_cycle_ns, 5'000'000'000);
  EXPECT_EQ(s.last_cycle_ns, 5'000'000'000 + 9 * loop.config.period_ns);
  EXPECT_EQ(loop.executive->computeTime().count(), 10U);
  EXPECT_EQ(loop.executive->wakeupLatency().count(), 0U) << "no wake-up in free run";
  EXPECT_EQ(loop.executive->lastState().state, SafetyState::kDisabled);
}

TEST(CyclicExecutive, ALateCycleIsAnOverrunAndItsMissedPeriodsAreSkipped) {
  // Free run charges each cycle its real compute time, so on a loaded machine
  // any cycle may overrun too: the checks are on the late cycle's own share.
  Loop loop(Loop::freeRun());
  loop.executive->runOnCallingThread(3);
  const std::int64_t period = loop.config.period_ns;
  const ExecutiveStats before = loop.executive->stats();
  loop.hardware->injectLateCycle(2 * period + period / 2);  // the next read takes 2.5 periods
  loop.executive->runOnCallingThread(1);
  const ExecutiveStats late = loop.executive->stats();
  EXPECT_EQ(late.overruns, before.overruns + 1);
  const std::uint64_t skipped = late.skipped_periods - before.skipped_periods;
  EXPECT_GE(skipped, 2U);  // at least 2.5 periods of work: 2 deadlines missed
  loop.executive->runOnCallingThread(1);
  const ExecutiveStats& after = loop.executive->stats();
  // The cycle after the late one starts at the first deadline not yet passed.
  EXPECT_EQ(after.last_cycle_ns,
            before.last_cycle_ns + period + static_cast<std::int64_t>(1 + skipped) * period);
  EXPECT_EQ(loop.controller->status().overruns, after.overruns)
      << "the controller was told about the overrun";
}

TEST(CyclicExecutive, SimulatedTimeAloneWhenFreeRunOverrunsAreOff) {
  // The physics bench: a slow cycle on a loaded host must not change the
  // experiment (no overrun, no skipped simulated periods).
  ExecutiveOptions o = Loop::freeRun();
  o.free_run_overruns = false;
  Loop loop(o);
  loop.executive->runOnCallingThread(3);
  const std::int64_t period = loop.config.period_ns;
  const std::int64_t before_ns = loop.executive->stats().last_cycle_ns;
  loop.hardware->injectLateCycle(2 * period + period / 2);
  loop.executive->runOnCallingThread(2);
  const ExecutiveStats& s = loop.executive->stats();
  EXPECT_EQ(s.overruns, 0U);
  EXPECT_EQ(s.skipped_periods, 0U);
  EXPECT_EQ(s.last_cycle_ns, before_ns + 2 * period);
  EXPECT_EQ(loop.controller->status().overruns, 0U);
}

TEST(CyclicExecutive, AFullStateRingDropsAndCountsSamples) {
  Loop loop(Loop::freeRun());
  const std::size_t capacity = decltype(loop.channels->states)::capacity();
  loop.executive->runOnCallingThread(capacity + 76);
  EXPECT_EQ(loop.executive->stats().state_samples_dropped, 76U);
  StateSample s;
  std::size_t popped = 0;
  std::uint64_t last_cycle = 0;
  while (loop.channels->states.tryPop(s)) {
    last_cycle = s.cycle;
    ++popped;
  }
  EXPECT_EQ(popped, capacity);
  EXPECT_LT(last_cycle, capacity + 76U);
}

TEST(CyclicExecutive, StatusCarriesTheLatencySummaryEveryNCycles) {
  ExecutiveOptions o = Loop::freeRun();
  o.status_every_cycles = 5;
  Loop loop(o);
  loop.executive->runOnCallingThread(12);  // snapshots at cycles 0, 5, 10
  StatusSnapshot status;
  ASSERT_TRUE(loop.channels->status.read(status));
  EXPECT_EQ(status.cycles, loop.controller->status().cycles - 1)
      << "the snapshot of cycle 10, not 11";
  EXPECT_GT(status.compute.max_us, 0.0);
  EXPECT_GE(status.compute.max_us, status.compute.p99_us);
  EXPECT_FALSE(loop.channels->status.read(status)) << "one snapshot per write";
}

TEST(CyclicExecutive, CommandsAndSetpointsReachTheController) {
  Loop loop(Loop::freeRun());
  loop.executive->runOnCallingThread(1);
  ASSERT_TRUE(loop.channels->commands.tryPush(Command{CommandKind::kEnable, 7}));
  Setpoint sp;
  sp.sequence = 1;
  sp.stamp_ns = loop.executive->stats().last_cycle_ns;
  sp.joint_count = static_cast<std::uint32_t>(loop.config.actuators.size());
  loop.channels->setpoints.write(sp);
  loop.executive->runOnCallingThread(1);
  EXPECT_EQ(loop.executive->stats().commands_applied, 1U);
  EXPECT_EQ(loop.executive->stats().setpoints_offered, 1U);
  EXPECT_EQ(loop.controller->status().last_command_sequence, 7U);
  EXPECT_EQ(loop.executive->lastState().state, SafetyState::kEnabled);
}

TEST(CyclicExecutive, AFailedWriteReachesTheControllerAsAHalError) {
  const hal::RobotConfig config = gifu();
  FailingWriteHal hal(config.actuators.size(), 3);
  Controller controller(config, ControllerOptions{});
  auto channels = std::make_unique<ControllerChannels>();
  auto executive = std::make_unique<CyclicExecutive>(controller, hal, *channels, Loop::freeRun());
  executive->runOnCallingThread(3);
  EXPECT_EQ(executive->stats().hal_write_errors, 0U);
  ASSERT_EQ(controller.status().state, SafetyState::kDisabled)
      << toString(controller.status().fault);
  executive->runOnCallingThread(1);  // the 4th write fails
  EXPECT_EQ(executive->stats().hal_write_errors, 1U);
  executive->runOnCallingThread(1);  // ... and this cycle's controller knows
  EXPECT_EQ(controller.status().state, SafetyState::kFault);
  EXPECT_EQ(controller.status().fault, FaultCode::kHalError);
}

TEST(CyclicExecutive, ARefusedThreadSetUpRunsNoCycleUnlessAllowed) {
  ExecutiveOptions o = Loop::freeRun();
  o.rt.priority = 1000;  // no such SCHED_FIFO priority: refused (EINVAL) even as root
  o.max_cycles = 20;
  {
    Loop loop(o);
    const RtSetupReport report = loop.executive->start(/*allow_refused=*/false);
    EXPECT_FALSE(report.allOk());
    EXPECT_NE(report.describeFailures().find("sched_fifo"), std::string::npos);
    EXPECT_FALSE(loop.executive->running());
    EXPECT_TRUE(loop.executive->waitForEnd(std::chrono::seconds(1)));
    loop.executive->stop();
    EXPECT_EQ(loop.executive->stats().cycles, 0U);
  }
  {
    Loop loop(o);
    const RtSetupReport report = loop.executive->start(/*allow_refused=*/true);
    EXPECT_FALSE(report.allOk());
    ASSERT_TRUE(loop.executive->waitForEnd(std::chrono::seconds(30)));
    loop.executive->stop();
    EXPECT_EQ(loop.executive->stats().cycles, 20U);
    EXPECT_GE(loop.executive->stats().rt_thread_minor_faults, 0);
  }
}

TEST(CyclicExecutive, RealTimeModeSleepsToDeadlinesAndRecordsEveryWakeUp) {
  ExecutiveOptions o;
  o.mode = ClockMode::kRealTime;
  o.max_cycles = 25;
  o.rt_thread_setup = false;  // default scheduling: this test is about bookkeeping
  Loop loop(o);
  (void)loop.executive->start(true);
  ASSERT_TRUE(loop.executive->waitForEnd(std::chrono::seconds(30)));
  loop.executive->stop();
  const ExecutiveStats& s = loop.executive->stats();
  EXPECT_EQ(s.cycles, 25U);
  EXPECT_EQ(loop.executive->wakeupLatency().count(), 25U);
  EXPECT_EQ(loop.executive->computeTime().count(), 25U);
  // Deadlines are a period apart: the span covers 24 periods plus what overran.
  EXPECT_GE(s.last_cycle_ns - s.first_cycle_ns, 24 * loop.config.period_ns);
}

}  // namespace
}  // namespace skillsynth::rt

namespace skillsynth::rt {
namespace {

TEST(CyclicExecutive, DeadlineControlTimeKeepsTheControllerOnThePeriodGrid) {
  ExecutiveOptions o;
  o.mode = ClockMode::kRealTime;
  o.control_time = ControlTime::kDeadline;
  o.max_cycles = 15;
  o.rt_thread_setup = false;
  Loop loop(o);
  (void)loop.executive->start(true);
  ASSERT_TRUE(loop.executive->waitForEnd(std::chrono::seconds(30)));
  loop.executive->stop();
  const ExecutiveStats& s = loop.executive->stats();
  ASSERT_EQ(s.cycles, 15U);
  // Wake-ups are late by something; the controller's time is not.
  EXPECT_EQ((s.last_cycle_ns - s.first_cycle_ns) % loop.config.period_ns, 0);
  EXPECT_EQ((loop.executive->lastState().stamp_ns - s.first_cycle_ns) % loop.config.period_ns, 0);
  EXPECT_GT(loop.executive->wakeupLatency().maxNs(), 0U);
}

}  // namespace
}  // namespace skillsynth::rt
