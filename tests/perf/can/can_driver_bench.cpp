// Per-cycle driver time of the CAN backends on the virtual bus: one
// readFromRt (drain and decode) plus one writeFromRt (encode and send burst).
//  - BM_Cia402DriverCycle6: 6 CiA 402 drives (UR5, two buses): the peer
//    answers each SYNC with six fixed TPDO1 frames (a copy per frame), so the
//    figure is the driver's work plus the cheapest possible peer;
//  - BM_PackedHandDriverCycle16: the 16-joint Gifu hand, four command and four
//    feedback frames, same kind of fixed peer;
//  - BM_*WithEmulator: the same cycle with the emulated drives (or hand) and
//    the bench plant behind the bus, as in the bench tests and --can-sim.
// Run: build/release/tests/perf/can/can_driver_bench --benchmark_repetitions=5
//      --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <vector>

#include "skillsynth/can/can_backend.hpp"
#include "skillsynth/can/can_config_loader.hpp"
#include "skillsynth/can/cia301.hpp"
#include "skillsynth/can/cia402.hpp"
#include "skillsynth/can/packed_frames.hpp"
#include "skillsynth/can/pdo_codec.hpp"
#include "skillsynth/can/sim/drive_emulator.hpp"
#include "skillsynth/can/sim/packed_hand_emulator.hpp"
#include "skillsynth/can/sim/virtual_can_rig.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"

namespace skillsynth::can {
namespace {

std::filesystem::path configPath(const char* name) {
  const char* src = std::getenv("SKILLSYNTH_SOURCE_DIR");
  return std::filesystem::path(src != nullptr ? src : ".") / "config" / name;
}

// The buses of a robot with the emulator behind them for start-up, then a
// fixed answering peer for the measured cycles.
struct FixedPeerBench {
  explicit FixedPeerBench(const char* file)
      : robot(hal::loadRobotConfig(configPath(file))),
        config(loadCanConfig(configPath(file), robot)) {
    std::vector<std::unique_ptr<CanBus>> controller_ends;
    std::vector<CanBus*> peer_raw;
    for (std::size_t b = 0; b < config.buses.size(); ++b) {
      networks.push_back(std::make_unique<VirtualCanNetwork>(config.buses[b].interface));
      controller_ends.push_back(networks[b]->open(CanBackend::controllerOptions(config, b)));
      peers.push_back(networks[b]->open({}));
      peer_raw.push_back(peers.back().get());
    }
    if (config.has_cia402) {
      drives = std::make_unique<sim::DriveEmulator>(robot, config, peer_raw);
    } else {
      hand = std::make_unique<sim::PackedHandEmulator>(robot, config,
                                                       *peer_raw[config.packed.bus_index]);
    }
    for (std::size_t b = 0; b < peers.size(); ++b) {
      VirtualCanEndpoint* self = peers[b].get();
      peers[b]->setListener([this, b, self](const CanFrame& f) {
        if (emulate) {
          if (drives) {
            drives->onFrame(b, f);
          } else {
            hand->onFrame(f);
          }
          return;
        }
        answerFixed(b, *self, f);
      });
    }
    backend = std::make_unique<CanBackend>(robot, config, std::move(controller_ends));
    backend->hardware().start();
    // The fixed answers: what the drives sent last, statusword OPERATION ENABLED.
    for (std::size_t i = 0; i < robot.actuators.size(); ++i) {
      if (config.has_cia402) {
        const Cia402DriveConfig& d = config.cia402.drives[i];
        tpdo.push_back(
            {d.bus_index,
             encodeTxPdo1(
                 d.node_id,
                 TxPdo1{cia402::statuswordFor(cia402::DriveState::kOperationEnabled), 1000, 10})});
      }
    }
    if (config.has_packed) {
      const std::size_t frames = (robot.actuators.size() + 3) / 4;
      for (std::size_t k = 0; k < frames; ++k) {
        tpdo.push_back({config.packed.bus_index,
                        encodePacked(config.packed.feedback_base_id + static_cast<std::uint32_t>(k),
                                     PackedValues{1, 2, 3, 4})});
      }
      last_command_id = config.packed.command_base_id + static_cast<std::uint32_t>(frames - 1);
    }
    emulate = false;
  }

  void answerFixed(std::size_t bus, VirtualCanEndpoint& self, const CanFrame& f) noexcept {
    const bool trigger = config.has_cia402 ? cia301::isSync(f) : f.id == last_command_id;
    if (!trigger) {
      return;
    }
    for (const auto& [b, frame] : tpdo) {
      if (b == bus) {
        (void)self.trySend(frame);
      }
    }
  }

  hal::RobotConfig robot;
  CanConfig config;
  std::vector<std::unique_ptr<VirtualCanNetwork>> networks;
  std::vector<std::unique_ptr<VirtualCanEndpoint>> peers;
  std::unique_ptr<sim::DriveEmulator> drives;
  std::unique_ptr<sim::PackedHandEmulator> hand;
  std::unique_ptr<CanBackend> backend;
  std::vector<std::pair<std::size_t, CanFrame>> tpdo;
  std::uint32_t last_command_id = 0;
  bool emulate = true;
};

void driverCycles(benchmark::State& state, hal::HardwareInterface& hw, std::size_t n) {
  hal::SensorFrame sensors;
  hal::OutputFrame outputs;
  outputs.actuator_count = n;
  double u = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(hw.readFromRt(sensors));
    for (std::size_t i = 0; i < n; ++i) {
      outputs.output[i] = u;
    }
    u = u > 5.0 ? -5.0 : u + 0.01;
    benchmark::DoNotOptimize(hw.writeFromRt(outputs));
    benchmark::ClobberMemory();
  }
  state.counters["joints"] = static_cast<double>(n);
}

void BM_Cia402DriverCycle6(benchmark::State& state) {
  FixedPeerBench b("ur5.yaml");
  driverCycles(state, b.backend->hardware(), b.robot.actuators.size());
  if (!b.backend->faultReport().empty()) {
    state.SkipWithError(b.backend->faultReport().c_str());
  }
}
BENCHMARK(BM_Cia402DriverCycle6);

void BM_PackedHandDriverCycle16(benchmark::State& state) {
  FixedPeerBench b("gifu_hand.yaml");
  driverCycles(state, b.backend->hardware(), b.robot.actuators.size());
  if (!b.backend->faultReport().empty()) {
    state.SkipWithError(b.backend->faultReport().c_str());
  }
}
BENCHMARK(BM_PackedHandDriverCycle16);

void BM_Cia402DriverCycle6WithEmulator(benchmark::State& state) {
  const hal::RobotConfig robot = hal::loadRobotConfig(configPath("ur5.yaml"));
  sim::VirtualCanRig rig(robot, loadCanConfig(configPath("ur5.yaml"), robot));
  rig.hardware().start();
  driverCycles(state, rig.hardware(), robot.actuators.size());
}
BENCHMARK(BM_Cia402DriverCycle6WithEmulator);

void BM_PackedHandDriverCycle16WithEmulator(benchmark::State& state) {
  const hal::RobotConfig robot = hal::loadRobotConfig(configPath("gifu_hand.yaml"));
  sim::VirtualCanRig rig(robot, loadCanConfig(configPath("gifu_hand.yaml"), robot));
  rig.hardware().start();
  driverCycles(state, rig.hardware(), robot.actuators.size());
}
BENCHMARK(BM_PackedHandDriverCycle16WithEmulator);

}  // namespace
}  // namespace skillsynth::can
