#pragma once
// The Gifu Hand's Comedi boards as fakes in front of the bench plant, for
// tests that put the real DAQ driver in a loop: the D/A board's write list
// turns the driver's codes back into volts and steps the plant one period
// (what the amplifiers and motors do during the cycle); the plant's encoder
// counts and A/D codes then become the boards' inputs, and its simulated time
// the driver's sampling clock. The driver is built, not started.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>

#include "skillsynth/drivers/daq/daq_config_loader.hpp"
#include "skillsynth/drivers/daq/daq_hardware.hpp"
#include "skillsynth/drivers/daq/fake/fake_layout.hpp"
#include "skillsynth/hal/mock/mock_hardware.hpp"

namespace skillsynth::test {

class DaqPlantBoards {
 public:
  explicit DaqPlantBoards(hal::RobotConfig robot)
      : robot_(std::move(robot)),
        config_(drivers::daq::loadDaqConfig(robot_)),
        boards_(drivers::daq::fake::fakeBoardsFor(config_, robot_)),
        plant_(std::make_unique<hal::mock::MockHardware>(robot_, hal::mock::MockOptions{})),
        hw_(std::make_unique<drivers::daq::DaqHardware>(
            robot_, config_, boards_.opener(), drivers::daq::DaqHardwareOptions{false, &clock_})) {
    for (auto& b : boards_.boards) {
      b->keepHistory(false);
    }
    plant_->start();
    feedInputs();
    boards_.board(config_.dac[0].device).onWriteList([this](drivers::daq::fake::FakeBoard& dac) {
      hal::OutputFrame volts;
      volts.actuator_count = robot_.actuators.size();
      for (std::size_t a = 0; a < volts.actuator_count; ++a) {
        volts.output[a] = drivers::daq::toPhysical(
            hw_->ranges().dac[a], dac.output(config_.dac[a].subdevice, config_.dac[a].channel));
      }
      (void)plant_->writeFromRt(volts);
      ++plant_steps_;
      feedInputs();
    });
  }

  [[nodiscard]] const hal::RobotConfig& robot() const { return robot_; }
  [[nodiscard]] const drivers::daq::DaqConfig& config() const { return config_; }
  [[nodiscard]] drivers::daq::fake::FakeBoard& board(std::size_t d) { return boards_.board(d); }
  [[nodiscard]] hal::mock::MockHardware& plant() { return *plant_; }
  [[nodiscard]] const hal::mock::MockHardware& plant() const { return *plant_; }
  [[nodiscard]] drivers::daq::DaqHardware& hw() { return *hw_; }
  /// D/A writes so far: each stepped the plant one period.
  [[nodiscard]] std::size_t plantSteps() const { return plant_steps_; }

 private:
  class PlantClock final : public drivers::daq::SampleClock {
   public:
    [[nodiscard]] std::uint64_t nowNs() const noexcept override { return stamp_ns; }
    std::uint64_t stamp_ns = 0;
  };

  void feedInputs() {
    hal::SensorFrame frame;
    (void)plant_->readFromRt(frame);
    clock_.stamp_ns = frame.stamp_ns;
    for (std::size_t a = 0; a < robot_.actuators.size(); ++a) {
      const auto& c = config_.counters[a];
      boards_.board(c.device).setInput(c.subdevice, c.channel, frame.encoder_counts[a]);
      const auto& i = config_.adc[a];
      boards_.board(i.device).setInput(i.subdevice, i.channel,
                                       static_cast<std::uint32_t>(frame.adc_codes[a]));
    }
  }

  hal::RobotConfig robot_;
  drivers::daq::DaqConfig config_;
  drivers::daq::fake::FakeBoardSet boards_;
  std::unique_ptr<hal::mock::MockHardware> plant_;
  PlantClock clock_;  // before hw_ is used: only its address is taken above
  std::unique_ptr<drivers::daq::DaqHardware> hw_;
  std::size_t plant_steps_ = 0;
};

}  // namespace skillsynth::test
