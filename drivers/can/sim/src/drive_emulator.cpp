#include "skillsynth/can/sim/drive_emulator.hpp"

#include <cmath>
#include <stdexcept>

#include "skillsynth/can/cia301.hpp"
#include "skillsynth/can/pdo_codec.hpp"
#include "skillsynth/hal/conversions.hpp"

namespace skillsynth::can::sim {

using cia402::DriveState;

DriveEmulator::DriveEmulator(const hal::RobotConfig& robot, const CanConfig& config,
                             std::vector<CanBus*> buses)
    : buses_(std::move(buses)), period_ns_(robot.period_ns) {
  if (!config.has_cia402) {
    throw std::invalid_argument(robot.source_file + ": can: no cia402 section to emulate");
  }
  if (buses_.size() != config.buses.size()) {
    throw std::invalid_argument("DriveEmulator: bus endpoints do not match can.buses");
  }
  bus_silent_.assign(buses_.size(), false);
  bus_off_hooks_.resize(buses_.size());
  for (const Cia402DriveConfig& d : config.cia402.drives) {
    Node n;
    n.id = d.node_id;
    n.bus = d.bus_index;
    nodes_.push_back(n);
  }
  plant_ = std::make_unique<hal::mock::MockHardware>(robot, hal::mock::MockOptions{});
  plant_->start();
  outputs_.actuator_count = nodes_.size();
  (void)plant_->readFromRt(sensors_);
}

void DriveEmulator::send(std::size_t bus, const CanFrame& frame) noexcept {
  if (!bus_silent_[bus]) {
    (void)buses_[bus]->trySend(frame);
  }
}

std::uint16_t DriveEmulator::statuswordOf(const Node& n) const noexcept {
  std::uint16_t sw = n.machine.statusword();
  if (n.od.mode == cia402::kModeHoming) {
    sw |= n.homing_attained ? cia402::kSwHomingAttained | cia402::kSwTargetReached : 0;
    sw |= n.homing_error ? cia402::kSwHomingError : 0;
  }
  return sw;
}

void DriveEmulator::applyControlword(Node& n, std::size_t actuator,
                                     std::uint16_t controlword) noexcept {
  n.machine.applyControlword(controlword);
  const bool start = (controlword & cia402::kCwHomingStart) != 0;
  if (start && !n.homing_start_high && n.od.mode == cia402::kModeHoming &&
      n.machine.state() == cia402::DriveState::kOperationEnabled) {
    n.homing_attained = false;
    n.homing_error = false;
    if (n.od.homing_method == cia402::kHomingOnCurrentPosition ||
        n.od.homing_method == cia402::kHomingOnCurrentPositionOld) {
      // The current position becomes the home offset (wraps as the 32-bit
      // position actual does).
      n.position_offset_counts =
          static_cast<std::uint32_t>(n.od.home_offset) - sensors_.encoder_counts[actuator];
      n.homing_attained = true;
    } else {
      n.homing_error = true;
    }
  }
  n.homing_start_high = start;
}

void DriveEmulator::resetNode(Node& n) noexcept {
  n.machine.reset();
  n.od.reset(n.id);
  n.position_offset_counts = 0;
  n.homing_start_high = false;
  n.homing_attained = false;
  n.homing_error = false;
  n.target = 0;
  n.nmt = Nmt::kPreOperational;
  send(n.bus, cia301::makeHeartbeat(n.id, cia301::NmtState::kBootUp));
  n.machine.initialised();
  n.next_heartbeat_ns = now_ns_;
}

void DriveEmulator::onSdo(Node& n, const cia301::SdoMessage& m) noexcept {
  using namespace cia301;
  if (m.kind == SdoKind::kAbort) {
    return;
  }
  if (m.kind == SdoKind::kDownload) {
    if (const std::optional<std::uint32_t> abort = n.od.write(m.at, m.value, m.size)) {
      ++counters_.sdo_aborts;
      send(n.bus, makeSdoAbort(kSdoResponseBase, n.id, m.at, *abort));
      return;
    }
    ++counters_.sdo_answers;
    send(n.bus, makeSdoDownloadAck(n.id, m.at));
    return;
  }
  // Uploads: device type (1000h: 0x00020192 = CiA 402 profile, servo drive,
  // CiA 402-2 6.1.1), statusword, mode display, position actual.
  const std::size_t i = static_cast<std::size_t>(&n - nodes_.data());
  std::optional<std::pair<std::uint32_t, std::uint8_t>> v;
  if (m.at == SdoAddress{0x1000, 0}) {
    v = {0x00020192U, 4};
  } else if (m.at == SdoAddress{cia402::kStatusword, 0}) {
    v = {statuswordOf(n), 2};
  } else if (m.at == SdoAddress{cia402::kModesOfOperationDisplay, 0}) {
    v = {static_cast<std::uint8_t>(n.od.mode), 1};
  } else if (m.at == SdoAddress{cia402::kPositionActual, 0}) {
    v = {sensors_.encoder_counts[i] + n.position_offset_counts, 4};
  }
  if (!v) {
    ++counters_.sdo_aborts;
    send(n.bus, makeSdoAbort(kSdoResponseBase, n.id, m.at, kAbortNoObject));
    return;
  }
  ++counters_.sdo_answers;
  send(n.bus, makeSdoUploadReply(n.id, m.at, v->first, v->second));
}

void DriveEmulator::onSync(std::size_t bus) noexcept {
  // The first bus's SYNC clocks the plant: one period of every joint at once.
  if (bus == 0) {
    ++counters_.syncs;
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      Node& n = nodes_[i];
      n.machine.settle();
      const bool drive = n.nmt == Nmt::kOperational && n.machine.torqueEnabled();
      outputs_.output[i] = drive ? static_cast<double>(n.target) : 0.0;
    }
    (void)plant_->writeFromRt(outputs_);
    (void)plant_->readFromRt(sensors_);
    if (sync_clock_) {
      advanceTime(period_ns_);
    }
  }
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    Node& n = nodes_[i];
    if (n.bus != bus || n.nmt != Nmt::kOperational || !n.od.tpdoValid() || n.drop_tpdo) {
      continue;
    }
    TxPdo1 pdo;
    pdo.statusword = statuswordOf(n);
    pdo.position_counts =
        static_cast<std::int32_t>(sensors_.encoder_counts[i] + n.position_offset_counts);
    pdo.current_per_mille = static_cast<std::int16_t>(sensors_.adc_codes[i] - 32768);
    send(bus, encodeTxPdo1(n.id, pdo));
    ++counters_.tpdos_sent;
  }
}

void DriveEmulator::onFrame(std::size_t bus, const CanFrame& frame) noexcept {
  if (bus >= buses_.size() || bus_silent_[bus] || frame.isError()) {
    return;
  }
  if (cia301::isSync(frame)) {
    onSync(bus);
    return;
  }
  if (const std::optional<cia301::NmtMessage> nmt = cia301::decodeNmt(frame)) {
    for (Node& n : nodes_) {
      if (n.bus != bus || (nmt->node != 0 && nmt->node != n.id)) {
        continue;
      }
      switch (nmt->command) {
        case cia301::NmtCommand::kResetNode:
        case cia301::NmtCommand::kResetCommunication:
          resetNode(n);
          break;
        case cia301::NmtCommand::kStart:
          n.nmt = n.nmt == Nmt::kOff ? Nmt::kOff : Nmt::kOperational;
          break;
        case cia301::NmtCommand::kStop:
          n.nmt = n.nmt == Nmt::kOff ? Nmt::kOff : Nmt::kStopped;
          break;
        case cia301::NmtCommand::kEnterPreOperational:
          n.nmt = n.nmt == Nmt::kOff ? Nmt::kOff : Nmt::kPreOperational;
          break;
      }
    }
    return;
  }
  if (const std::optional<cia301::Heartbeat> hb = cia301::decodeHeartbeat(frame)) {
    for (const Node& n : nodes_) {
      if (n.bus == bus && n.od.consumer_heartbeat != 0 && n.od.consumerNode() == hb->node) {
        last_controller_heartbeat_ns_ = now_ns_;
        heartbeat_lost_ = false;
        break;
      }
    }
    return;
  }
  if (const std::optional<cia301::SdoMessage> sdo = cia301::decodeSdoRequest(frame)) {
    for (Node& n : nodes_) {
      if (n.bus == bus && n.id == sdo->node && n.nmt != Nmt::kOff && n.nmt != Nmt::kStopped) {
        onSdo(n, *sdo);
      }
    }
    return;
  }
  for (Node& n : nodes_) {
    if (n.bus != bus || n.nmt != Nmt::kOperational || !n.od.rpdoValid()) {
      continue;
    }
    if (const std::optional<RxPdo1> pdo = decodeRxPdo1(frame, n.id, DriveMode::kCyclicSyncTorque)) {
      ++counters_.rpdos_taken;
      applyControlword(n, static_cast<std::size_t>(&n - nodes_.data()), pdo->controlword);
      n.target = pdo->target;
      return;
    }
  }
}

void DriveEmulator::poll() noexcept {
  CanFrame frame;
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    while (buses_[b]->tryReceive(frame) == CanIoStatus::kOk) {
      onFrame(b, frame);
    }
  }
}

void DriveEmulator::produceHeartbeats() noexcept {
  for (Node& n : nodes_) {
    if (n.nmt == Nmt::kOff || n.od.producer_heartbeat_ms == 0 || now_ns_ < n.next_heartbeat_ns) {
      continue;
    }
    const cia301::NmtState state = n.nmt == Nmt::kOperational ? cia301::NmtState::kOperational
                                   : n.nmt == Nmt::kStopped   ? cia301::NmtState::kStopped
                                                              : cia301::NmtState::kPreOperational;
    send(n.bus, cia301::makeHeartbeat(n.id, state));
    n.next_heartbeat_ns =
        now_ns_ + static_cast<std::int64_t>(n.od.producer_heartbeat_ms) * 1'000'000;
  }
}

void DriveEmulator::checkConsumers() noexcept {
  if (last_controller_heartbeat_ns_ < 0 || heartbeat_lost_) {
    return;  // CiA 301 7.2.8.3.2.3: the consumer starts with the first heartbeat received
  }
  bool lost = false;
  for (Node& n : nodes_) {
    const std::int64_t limit_ns = static_cast<std::int64_t>(n.od.consumerMs()) * 1'000'000;
    if (n.od.consumer_heartbeat == 0 || limit_ns == 0 ||
        now_ns_ - last_controller_heartbeat_ns_ <= limit_ns) {
      continue;
    }
    lost = true;
    // Heartbeat event: EMCY 8130h, then the abort connection reaction (6007h):
    // 3 = quick stop, 2 = disable voltage, 1 = fault.
    cia301::Emergency e;
    e.node = n.id;
    e.error_code = cia402::kErrorHeartbeat;
    e.error_register = 0x11;  // generic + communication (CiA 301 7.5.2.2)
    send(n.bus, cia301::makeEmergency(e));
    ++counters_.emcys_sent;
    if (n.od.abort_connection_option == 3) {
      n.machine.applyControlword(cia402::kCwQuickStop);
    } else if (n.od.abort_connection_option == 2) {
      n.machine.applyControlword(cia402::kCwDisableVoltage);
    } else {
      n.machine.fault();
    }
    n.target = 0;
  }
  if (lost) {
    heartbeat_lost_ = true;
    ++counters_.heartbeat_losses;
  }
}

void DriveEmulator::advanceTime(std::int64_t dt_ns) noexcept {
  now_ns_ += dt_ns;
  checkConsumers();
  produceHeartbeats();
  if (heartbeat_lost_) {
    for (Node& n : nodes_) {
      n.machine.settle();  // the quick stop completes; the power stage is off
    }
  }
}

void DriveEmulator::dropTpdos(std::size_t actuator, bool on) noexcept {
  nodes_[actuator].drop_tpdo = on;
}

void DriveEmulator::injectEmergency(std::size_t actuator, std::uint16_t error_code) noexcept {
  Node& n = nodes_[actuator];
  cia301::Emergency e;
  e.node = n.id;
  e.error_code = error_code;
  e.error_register = 0x01;
  send(n.bus, cia301::makeEmergency(e));
  ++counters_.emcys_sent;
  n.machine.fault();
  n.target = 0;
}

void DriveEmulator::injectBusOff(std::size_t bus) noexcept {
  if (bus_off_hooks_[bus]) {
    bus_off_hooks_[bus]();
  }
  bus_silent_[bus] = true;
  for (Node& n : nodes_) {
    if (n.bus == bus) {
      n.target = 0;  // a drive that loses the bus stops (abort connection)
      n.machine.fault();
    }
  }
}

void DriveEmulator::setBusOffHook(std::size_t bus, std::function<void()> hook) {
  bus_off_hooks_.at(bus) = std::move(hook);
}

cia402::DriveState DriveEmulator::driveState(std::size_t actuator) const noexcept {
  return nodes_[actuator].machine.state();
}

const EmulatorObjects& DriveEmulator::objects(std::size_t actuator) const noexcept {
  return nodes_[actuator].od;
}

}  // namespace skillsynth::can::sim
