// Cost of one RT cycle for the 16-actuator Gifu Hand:
//  - BM_ControllerCycle16: Controller::cycle alone (decode, fault checks,
//    supervisor, linear interpolation of a 30 Hz stream, PD, encode), on a
//    fixed sensor frame;
//  - BM_FullCycleMock16: hal.readFromRt + Controller::cycle + hal.writeFromRt
//    on the mock plant (10 integration sub-steps per period per actuator);
//  - BM_ExecutiveCycleMock16: one cycle of the free-running executive (the
//    above plus channels, latency histograms, tracking statistics, status).
// Target (issue 2): the full 16-joint cycle under 2 us at the median.
// Run: build/loop-rel/tests/perf/rt/rt_loop_bench --benchmark_repetitions=10
//      --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

#include "skillsynth/hal/mock/mock_hardware.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/rt/controller.hpp"
#include "skillsynth/rt/cyclic_executive.hpp"

namespace skillsynth::rt {
namespace {

constexpr std::int64_t kStartNs = 1'000'000'000;
constexpr std::int64_t kSetpointEvery = 17;  // about 30 Hz at 500 Hz

// The cycle's cost, not homing: the plant's counters read the true angles.
hal::mock::MockOptions referencedMock() {
  hal::mock::MockOptions options;
  options.referenced_at_start = true;
  return options;
}

hal::RobotConfig gifu() {
  const char* src = std::getenv("SKILLSYNTH_SOURCE_DIR");
  return hal::loadRobotConfig(std::filesystem::path(src != nullptr ? src : ".") / "config" /
                              "gifu_hand.yaml");
}

Setpoint setpointAt(const hal::RobotConfig& config, std::uint64_t sequence, std::int64_t now_ns,
                    double q_rad) {
  Setpoint s;
  s.sequence = sequence;
  s.stamp_ns = now_ns;
  s.joint_count = static_cast<std::uint32_t>(config.actuators.size());
  for (std::uint32_t i = 0; i < s.joint_count; ++i) {
    s.position_rad[i] = q_rad;
  }
  return s;
}

/// Drives a controller to ENABLED on the mock and returns the time reached.
std::int64_t enable(const hal::RobotConfig& config, Controller& controller,
                    hal::HardwareInterface& hw, std::uint64_t& sequence) {
  hal::SensorFrame sensors;
  hal::OutputFrame outputs;
  StateSample state;
  std::int64_t now = kStartNs;
  for (int k = 0; k < 600; ++k, now += config.period_ns) {
    if (k == 1) {
      controller.applyCommand(Command{CommandKind::kEnable, 1});
    }
    if (k % kSetpointEvery == 0) {
      controller.offerSetpoint(setpointAt(config, ++sequence, now, 0.1), now);
    }
    const hal::HalStatus st = hw.readFromRt(sensors);
    controller.cycle(sensors, st, false, now, outputs, state);
    (void)hw.writeFromRt(outputs);
  }
  return now;
}

void BM_ControllerCycle16(benchmark::State& bench) {  // NOLINT(readability-identifier-naming)
  const hal::RobotConfig config = gifu();
  hal::mock::MockHardware hw(config, referencedMock());
  hw.start();
  Controller controller(config, ControllerOptions{InterpolationMode::kLinear});
  controller.setReferencedAtStart(hw);
  std::uint64_t sequence = 0;
  std::int64_t now = enable(config, controller, hw, sequence);
  hal::SensorFrame sensors;
  const hal::HalStatus st = hw.readFromRt(sensors);
  hal::OutputFrame outputs;
  StateSample state;
  std::int64_t k = 0;
  for (auto _ : bench) {
    if (++k % kSetpointEvery == 0) {
      // A slowly moving target so interpolation works, the PD output small.
      controller.offerSetpoint(
          setpointAt(config, ++sequence, now, 0.1 + 1e-4 * static_cast<double>(k % 64)), now);
    }
    controller.cycle(sensors, st, false, now, outputs, state);
    benchmark::DoNotOptimize(outputs);
    now += config.period_ns;
  }
  if (controller.status().state != SafetyState::kEnabled) {
    bench.SkipWithError("controller left ENABLED");
  }
}
BENCHMARK(BM_ControllerCycle16);

void BM_FullCycleMock16(benchmark::State& bench) {  // NOLINT(readability-identifier-naming)
  const hal::RobotConfig config = gifu();
  hal::mock::MockHardware hw(config, referencedMock());
  hw.start();
  Controller controller(config, ControllerOptions{InterpolationMode::kLinear});
  controller.setReferencedAtStart(hw);
  std::uint64_t sequence = 0;
  std::int64_t now = enable(config, controller, hw, sequence);
  hal::SensorFrame sensors;
  hal::OutputFrame outputs;
  StateSample state;
  std::int64_t k = 0;
  for (auto _ : bench) {
    if (++k % kSetpointEvery == 0) {
      controller.offerSetpoint(
          setpointAt(config, ++sequence, now, 0.1 + 1e-3 * static_cast<double>(k % 64)), now);
    }
    const hal::HalStatus st = hw.readFromRt(sensors);
    controller.cycle(sensors, st, false, now, outputs, state);
    benchmark::DoNotOptimize(hw.writeFromRt(outputs));
    now += config.period_ns;
  }
  if (controller.status().state != SafetyState::kEnabled) {
    bench.SkipWithError("controller left ENABLED");
  }
}
BENCHMARK(BM_FullCycleMock16);

struct Feeder {
  ControllerChannels* channels = nullptr;
  const hal::RobotConfig* config = nullptr;
  std::uint64_t sequence = 0;
  StateSample drained;
};

void feed(void* context, std::uint64_t cycle, std::int64_t now_ns) noexcept {
  auto* f = static_cast<Feeder*>(context);
  if (cycle == 1) {
    (void)f->channels->commands.tryPush(Command{CommandKind::kEnable, 1});
  }
  if (cycle % kSetpointEvery == 0) {
    f->channels->setpoints.write(setpointAt(*f->config, ++f->sequence, now_ns,
                                            0.1 + 1e-3 * static_cast<double>(cycle % 64)));
  }
  while (f->channels->states.tryPop(f->drained)) {
  }
}

void BM_ExecutiveCycleMock16(benchmark::State& bench) {  // NOLINT(readability-identifier-naming)
  const hal::RobotConfig config = gifu();
  hal::mock::MockHardware hw(config, referencedMock());
  hw.start();
  Controller controller(config, ControllerOptions{InterpolationMode::kLinear});
  controller.setReferencedAtStart(hw);
  auto channels = std::make_unique<ControllerChannels>();
  ExecutiveOptions options;
  options.mode = ClockMode::kFreeRun;
  options.period_ns = config.period_ns;
  options.free_run_start_ns = kStartNs;
  auto executive = std::make_unique<CyclicExecutive>(controller, hw, *channels, options);
  Feeder feeder{channels.get(), &config, 0, {}};
  executive->setHooks(LoopHooks{&feeder, &feed, nullptr, nullptr});
  executive->runOnCallingThread(600);  // enable, ramp, settle
  for (auto _ : bench) {
    executive->runOnCallingThread(1);
  }
  if (controller.status().state != SafetyState::kEnabled) {
    bench.SkipWithError("controller left ENABLED");
  }
}
BENCHMARK(BM_ExecutiveCycleMock16);

}  // namespace
}  // namespace skillsynth::rt
