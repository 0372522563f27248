#include "skillsynth/can/cia402_hardware.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "skillsynth/base/monotonic_clock.hpp"
#include "skillsynth/can/bus_error.hpp"
#include "skillsynth/can/cia301.hpp"
#include "skillsynth/can/pdo_codec.hpp"
#include "skillsynth/hal/conversions.hpp"

namespace skillsynth::can {
namespace {

using cia402::DriveState;

using base::monotonicNs;

std::string hex(std::uint32_t v, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%0*X", digits, v);
  return buf;
}

// PDO mapping entries: index << 16 | sub << 8 | bit length (CiA 301 7.5.2.36).
constexpr std::uint32_t mapEntry(std::uint16_t index, std::uint8_t sub, std::uint8_t bits) {
  return (static_cast<std::uint32_t>(index) << 16) | (static_cast<std::uint32_t>(sub) << 8) | bits;
}

}  // namespace

Cia402Hardware::Cia402Hardware(const hal::RobotConfig& robot, const CanConfig& config,
                               std::vector<CanBus*> buses)
    : count_(robot.actuators.size()), config_(config), buses_(std::move(buses)) {
  if (!config_.has_cia402) {
    throw std::invalid_argument(robot.source_file + ": can: no cia402 section");
  }
  if (buses_.size() != config_.buses.size()) {
    throw std::invalid_argument("Cia402Hardware: " + std::to_string(buses_.size()) +
                                " bus endpoints for " + std::to_string(config_.buses.size()) +
                                " configured buses");
  }
  if (count_ > hal::kMaxJoints || config_.cia402.drives.size() != count_) {
    throw std::invalid_argument("Cia402Hardware: drive count does not match the actuators");
  }
  for (std::size_t i = 0; i < count_; ++i) {
    const Cia402DriveConfig& c = config_.cia402.drives[i];
    drives_[i].node = c.node_id;
    drives_[i].bus = c.bus_index;
    drives_[i].actuator = c.actuator;
    drives_[i].status.node_id = c.node_id;
    const hal::ActuatorConfig* a = nullptr;
    for (const hal::ActuatorConfig& candidate : robot.actuators) {
      a = candidate.name == c.actuator ? &candidate : a;
    }
    if (a != nullptr && a->homing.method == hal::HomingMethod::kDrive) {
      drives_[i].drive_homing = true;
      drives_[i].homing_method = static_cast<std::int8_t>(a->homing.drive_method);
      // 607Ch is in position units (counts of 6064h), the joint's decoded scale.
      drives_[i].home_offset_counts = static_cast<std::int32_t>(std::llround(
          std::clamp(a->homing.drive_offset_rad / hal::EncoderDecoder(a->encoder).radPerCount(),
                     -2147483648.0, 2147483647.0)));
    }
  }
  bus_off_.assign(buses_.size(), false);
  dropped_seen_.assign(buses_.size(), 0);
  period_ns_ = robot.period_ns;
  const double period_s = static_cast<double>(period_ns_) * 1e-9;
  heartbeat_every_ = static_cast<std::uint32_t>(
      std::max(1.0, std::floor(config_.cia402.controller_heartbeat_s / period_s + 1e-9)));
}

void Cia402Hardware::handleFrame(std::size_t bus, const CanFrame& frame) noexcept {
  if (frame.isError()) {
    const BusErrorEvent e = decodeBusError(frame);
    if (e.bus_off) {
      bus_off_[bus] = true;
    }
    return;
  }
  // Node ids are unique per bus; a linear search over at most kMaxJoints
  // drives is cheaper than any index at six drives.
  const auto find = [&](std::uint8_t node) -> Drive* {
    for (std::size_t i = 0; i < count_; ++i) {
      if (drives_[i].node == node && drives_[i].bus == bus) {
        return &drives_[i];
      }
    }
    return nullptr;
  };
  if (const std::optional<std::uint8_t> node = txPdo1Node(frame)) {
    if (Drive* d = find(*node)) {
      const std::optional<TxPdo1> pdo = decodeTxPdo1(frame);
      d->fresh = true;
      d->status.statusword = pdo->statusword;
      d->status.state = cia402::stateFromStatusword(pdo->statusword);
      d->position_counts = pdo->position_counts;
      d->current_per_mille = pdo->current_per_mille;
    }
    return;
  }
  if (const std::optional<cia301::Emergency> emcy = cia301::decodeEmergency(frame)) {
    if (Drive* d = find(emcy->node); d != nullptr && emcy->error_code != 0) {
      d->status.emcy_code = emcy->error_code;
      if (started_) {
        trip(static_cast<std::size_t>(d - drives_.data()), DriveFault::kEmergency);
      }
    }
    return;
  }
  if (const std::optional<cia301::Heartbeat> hb = cia301::decodeHeartbeat(frame)) {
    if (Drive* d = find(hb->node)) {
      if (hb->state == cia301::NmtState::kBootUp) {
        d->booted = true;
      }
      if (started_ && hb->state != cia301::NmtState::kOperational) {
        trip(static_cast<std::size_t>(d - drives_.data()), DriveFault::kLeftOperational);
      }
    }
    return;
  }
  if (const std::optional<cia301::SdoMessage> sdo = cia301::decodeSdoResponse(frame)) {
    if (Drive* d = find(sdo->node)) {
      d->sdo_answered = true;
      d->sdo_aborted = sdo->kind == cia301::SdoKind::kAbort;
      d->sdo_abort = sdo->value;
    }
  }
}

void Cia402Hardware::drainAll() noexcept {
  CanFrame frame;
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    // Bounded: a bus cannot deliver more in one cycle than its queue holds;
    // the cap keeps a babbling node from holding the RT thread here.
    for (int n = 0; n < 1024; ++n) {
      if (buses_[b]->tryReceive(frame) != CanIoStatus::kOk) {
        break;
      }
      handleFrame(b, frame);
    }
  }
}

void Cia402Hardware::trip(std::size_t actuator, DriveFault fault) noexcept {
  DriveStatus& s = drives_[actuator].status;
  if (s.fault == DriveFault::kNone) {
    s.fault = fault;
  }
  if (faulted_ < 0) {
    faulted_ = static_cast<int>(actuator);
  }
  tripped_ = true;
}

hal::HalStatus Cia402Hardware::readFromRt(hal::SensorFrame& frame) noexcept {
  if (!started_) {
    return hal::HalStatus::kNotStarted;
  }
  drainAll();
  // Per actuator (the HAL contract, hal/cyclic_io.hpp): a drive whose TPDO1
  // did not come this cycle is a lost frame of that actuator only, which the
  // controller tolerates for lost_frame_tolerance cycles and then faults
  // naming it; a drive the backend gave up on (feedback timeout, EMCY or
  // FAULT state, its bus off) is a device error of that actuator. The whole
  // read fails only when the backend could not send.
  for (std::size_t i = 0; i < count_; ++i) {
    Drive& d = drives_[i];
    if (bus_off_[d.bus]) {
      trip(i, DriveFault::kBusOff);
    }
    if (d.fresh) {
      d.status.missing_cycles = 0;
    } else if (++d.status.missing_cycles >= config_.cia402.feedback_timeout_cycles) {
      trip(i, DriveFault::kFeedbackTimeout);
    }
    if (d.status.state == DriveState::kFault ||
        d.status.state == DriveState::kFaultReactionActive) {
      trip(i, DriveFault::kDriveFault);
    }
    frame.encoder_counts[i] = static_cast<std::uint32_t>(d.position_counts);
    frame.adc_codes[i] = static_cast<std::int32_t>(d.current_per_mille) + 32768;
    frame.status[i] = d.status.fault != DriveFault::kNone ? hal::ActuatorStatus::kDeviceError
                      : d.fresh                           ? hal::ActuatorStatus::kOk
                                                          : hal::ActuatorStatus::kNoData;
  }
  for (std::size_t i = 0; i < count_; ++i) {
    drives_[i].fresh = false;  // the next read wants the next SYNC's TPDO1
  }
  frame.actuator_count = count_;
  frame.stamp_ns = static_cast<std::uint64_t>(stamp_origin_ns_ +
                                              static_cast<std::int64_t>(syncs_sent_) * period_ns_);
  if (send_failed_) {
    trip(0, DriveFault::kSendFailed);
    return hal::HalStatus::kDeviceError;
  }
  return hal::HalStatus::kOk;
}

hal::HalStatus Cia402Hardware::sendCycle(const hal::OutputFrame* outputs, bool enable) noexcept {
  bool ok = true;
  for (std::size_t i = 0; i < count_; ++i) {
    Drive& d = drives_[i];
    RxPdo1 pdo;
    if (tripped_) {
      pdo.controlword = cia402::kCwQuickStop;  // quick stop on FAULT, zero torque
    } else {
      pdo.controlword = cia402::nextControlword(d.status.state, enable, d.fault_reset_high);
      d.fault_reset_high = (pdo.controlword & cia402::kCwFaultReset) != 0;
      if (d.homing_start && d.status.state == DriveState::kOperationEnabled) {
        pdo.controlword |= cia402::kCwHomingStart;
      }
      if (outputs != nullptr && d.status.state == DriveState::kOperationEnabled) {
        const double v = outputs->output[i];
        pdo.target = std::isfinite(v) ? static_cast<std::int32_t>(std::lround(v)) : 0;
      }
    }
    ok = buses_[d.bus]->trySend(encodeRxPdo1(d.node, config_.cia402.mode, pdo)) ==
             CanIoStatus::kOk &&
         ok;
  }
  // SYNC last on every bus that has drives: the RPDOs above are applied on it.
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    ok = buses_[b]->trySend(cia301::makeSync()) == CanIoStatus::kOk && ok;
  }
  ++syncs_sent_;
  if (cycles_ % heartbeat_every_ == 0) {
    const CanFrame hb =
        cia301::makeHeartbeat(config_.cia402.controller_node_id, cia301::NmtState::kOperational);
    for (CanBus* bus : buses_) {
      ok = bus->trySend(hb) == CanIoStatus::kOk && ok;
    }
  }
  ++cycles_;
  return ok ? hal::HalStatus::kOk : hal::HalStatus::kDeviceError;
}

hal::HalStatus Cia402Hardware::writeFromRt(const hal::OutputFrame& frame) noexcept {
  if (!started_) {
    return hal::HalStatus::kNotStarted;
  }
  const bool valid = frame.actuator_count == count_;
  const hal::HalStatus s = sendCycle(valid ? &frame : nullptr, true);
  if (s != hal::HalStatus::kOk) {
    send_failed_ = true;  // reported, and the drives stopped, by the next read
  }
  return valid ? s : hal::HalStatus::kDeviceError;
}

std::string Cia402Hardware::faultReport() const {
  std::string out;
  for (std::size_t i = 0; i < count_; ++i) {
    if (drives_[i].status.fault != DriveFault::kNone) {
      out += (out.empty() ? "" : "; ") + describe(drives_[i].actuator, drives_[i].status);
    }
  }
  return out;
}

std::uint64_t Cia402Hardware::droppedFrames() const noexcept {
  std::uint64_t n = 0;
  for (const CanBus* b : buses_) {
    n += b->droppedFrames();
  }
  return n;
}

// ---------------------------------------------------------------- start-up

void Cia402Hardware::sendOrThrow(std::size_t bus, const CanFrame& frame, const char* what) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const CanIoStatus s = buses_[bus]->trySend(frame);
    if (s == CanIoStatus::kOk) {
      return;
    }
    if (s != CanIoStatus::kWouldBlock) {
      throw std::runtime_error("CAN bus " + config_.buses[bus].name + " (" + buses_[bus]->name() +
                               "): sending " + what + ": " + std::string(toString(s)));
    }
    (void)buses_[bus]->waitReadable(1'000'000);  // let the queue drain a little
  }
  throw std::runtime_error("CAN bus " + buses_[bus]->name() + ": transmit queue stays full (" +
                           what + "): is anything on the bus acknowledging frames?");
}

bool Cia402Hardware::pumpUntil(double timeout_s, const std::function<bool()>& done) {
  const std::int64_t deadline = monotonicNs() + static_cast<std::int64_t>(timeout_s * 1e9);
  while (true) {
    drainAll();
    if (done()) {
      return true;
    }
    const std::int64_t left = deadline - monotonicNs();
    if (left <= 0) {
      return false;
    }
    bool any = false;
    for (CanBus* b : buses_) {
      any = b->waitReadable(std::min<std::int64_t>(left, 2'000'000)) || any;
    }
    if (!any && left < 2'000'000) {
      drainAll();
      return done();
    }
  }
}

void Cia402Hardware::sdoWrite(Drive& d, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                              std::uint8_t size) {
  d.sdo_answered = false;
  const std::string what = d.actuator + " (node " + std::to_string(d.node) + "): SDO write " +
                           hex(index, 4) + "h:" + hex(sub, 2) + " = 0x" + hex(value, 2 * size);
  sendOrThrow(d.bus, cia301::makeSdoDownload(d.node, {index, sub}, value, size), what.c_str());
  if (!pumpUntil(config_.cia402.sdo_timeout_s, [&] { return d.sdo_answered; })) {
    throw std::runtime_error(what + ": no answer within " +
                             std::to_string(config_.cia402.sdo_timeout_s) + " s");
  }
  if (d.sdo_aborted) {
    throw std::runtime_error(what + ": aborted by the drive, code 0x" + hex(d.sdo_abort, 8));
  }
}

void Cia402Hardware::configureDrive(Drive& d) {
  const Cia402Config& c = config_.cia402;
  const std::uint32_t node = d.node;
  const auto ms = [](double s) { return static_cast<std::uint32_t>(std::lround(s * 1000.0)); };
  if (d.drive_homing) {
    sdoWrite(d, cia402::kHomingMethod, 0, static_cast<std::uint8_t>(d.homing_method), 1);
    sdoWrite(d, cia402::kHomeOffset, 0, static_cast<std::uint32_t>(d.home_offset_counts), 4);
  }
  sdoWrite(d, cia402::kModesOfOperation, 0,
           static_cast<std::uint8_t>(d.drive_homing ? cia402::kModeHoming
                                                    : cia402::kModeCyclicSyncTorque),
           1);
  // Quick stop option 2 (slow down on the quick stop ramp, then switch on
  // disabled) and quick stop as the reaction to a lost controller (6007h = 3).
  sdoWrite(d, cia402::kQuickStopOption, 0, 2, 2);
  sdoWrite(d, cia402::kAbortConnectionOption, 0, 3, 2);
  // RPDO1 (1400h comm, 1600h mapping): disable, map, synchronous (type 1), enable.
  sdoWrite(d, 0x1400, 1, 0x80000000U | (cia301::kRpdo1Base + node), 4);
  sdoWrite(d, 0x1600, 0, 0, 1);
  sdoWrite(d, 0x1600, 1, mapEntry(cia402::kControlword, 0, 16), 4);
  sdoWrite(d, 0x1600, 2, mapEntry(cia402::kTargetTorque, 0, 16), 4);
  sdoWrite(d, 0x1600, 0, 2, 1);
  sdoWrite(d, 0x1400, 2, 1, 1);
  sdoWrite(d, 0x1400, 1, cia301::kRpdo1Base + node, 4);
  // TPDO1 (1800h comm, 1A00h mapping): sent on every SYNC (type 1).
  sdoWrite(d, 0x1800, 1, 0x80000000U | (cia301::kTpdo1Base + node), 4);
  sdoWrite(d, 0x1A00, 0, 0, 1);
  sdoWrite(d, 0x1A00, 1, mapEntry(cia402::kStatusword, 0, 16), 4);
  sdoWrite(d, 0x1A00, 2, mapEntry(cia402::kPositionActual, 0, 32), 4);
  sdoWrite(d, 0x1A00, 3, mapEntry(cia402::kCurrentActual, 0, 16), 4);
  sdoWrite(d, 0x1A00, 0, 3, 1);
  sdoWrite(d, 0x1800, 2, 1, 1);
  sdoWrite(d, 0x1800, 1, cia301::kTpdo1Base + node, 4);
  // Heartbeats: the drive's own (1017h) and its consumer of the controller
  // (1016h:01 = node << 16 | time ms, CiA 301 7.5.2.33).
  sdoWrite(d, 0x1017, 0, ms(c.drive_heartbeat_s), 2);
  sdoWrite(d, 0x1016, 1,
           (static_cast<std::uint32_t>(c.controller_node_id) << 16) | ms(c.consumer_heartbeat_s),
           4);
}

void Cia402Hardware::enableAll() {
  const std::int64_t deadline =
      monotonicNs() + static_cast<std::int64_t>(config_.cia402.state_timeout_s * 1e9);
  while (true) {
    bool all = true;
    for (std::size_t i = 0; i < count_; ++i) {
      all = all && drives_[i].status.state == DriveState::kOperationEnabled;
    }
    if (all) {
      return;
    }
    if (monotonicNs() > deadline) {
      std::string stuck;
      for (std::size_t i = 0; i < count_; ++i) {
        const Drive& d = drives_[i];
        if (d.status.state != DriveState::kOperationEnabled) {
          stuck += (stuck.empty() ? "" : ", ") + d.actuator + " (node " + std::to_string(d.node) +
                   ") stuck in " + std::string(cia402::toString(d.status.state)) +
                   " (statusword 0x" + hex(d.status.statusword, 4) + ")";
        }
      }
      throw std::runtime_error("CiA 402 enable: not OPERATION ENABLED within " +
                               std::to_string(config_.cia402.state_timeout_s) + " s: " + stuck);
    }
    hal::OutputFrame zero;
    zero.actuator_count = count_;
    if (sendCycle(&zero, true) != hal::HalStatus::kOk) {
      throw std::runtime_error("CiA 402 enable: a bus refused the cycle's frames");
    }
    // One period for the TPDOs of this SYNC to arrive.
    (void)pumpUntil(static_cast<double>(period_ns_) * 1e-9, [] { return false; });
  }
}

void Cia402Hardware::homeDrives() {
  bool any = false;
  for (std::size_t i = 0; i < count_; ++i) {
    drives_[i].homing_start = drives_[i].drive_homing;
    any = any || drives_[i].drive_homing;
  }
  if (!any) {
    return;
  }
  const std::int64_t deadline =
      monotonicNs() + static_cast<std::int64_t>(config_.cia402.state_timeout_s * 1e9);
  constexpr std::uint16_t kDone = cia402::kSwHomingAttained | cia402::kSwTargetReached;
  while (true) {
    bool all = true;
    for (std::size_t i = 0; i < count_; ++i) {
      const Drive& d = drives_[i];
      if (!d.drive_homing) {
        continue;
      }
      if ((d.status.statusword & cia402::kSwHomingError) != 0) {
        throw std::runtime_error(d.actuator + " (node " + std::to_string(d.node) +
                                 "): CiA 402 homing method " + std::to_string(d.homing_method) +
                                 " reported a homing error (statusword 0x" +
                                 hex(d.status.statusword, 4) + ")");
      }
      all = all && (d.status.statusword & kDone) == kDone;
    }
    if (all) {
      break;
    }
    if (monotonicNs() > deadline) {
      std::string open;
      for (std::size_t i = 0; i < count_; ++i) {
        const Drive& d = drives_[i];
        if (d.drive_homing && (d.status.statusword & kDone) != kDone) {
          open += (open.empty() ? "" : ", ") + d.actuator + " (node " + std::to_string(d.node) +
                  ", statusword 0x" + hex(d.status.statusword, 4) + ")";
        }
      }
      throw std::runtime_error("CiA 402 homing: not attained within " +
                               std::to_string(config_.cia402.state_timeout_s) + " s: " + open);
    }
    hal::OutputFrame zero;
    zero.actuator_count = count_;
    if (sendCycle(&zero, true) != hal::HalStatus::kOk) {
      throw std::runtime_error("CiA 402 homing: a bus refused the cycle's frames");
    }
    (void)pumpUntil(static_cast<double>(period_ns_) * 1e-9, [] { return false; });
  }
  // Homed: back to cyclic synchronous torque for the loop.
  for (std::size_t i = 0; i < count_; ++i) {
    Drive& d = drives_[i];
    d.homing_start = false;
    if (d.drive_homing) {
      sdoWrite(d, cia402::kModesOfOperation, 0,
               static_cast<std::uint8_t>(cia402::kModeCyclicSyncTorque), 1);
    }
  }
}

void Cia402Hardware::start() {
  started_ = false;
  tripped_ = false;
  send_failed_ = false;
  faulted_ = -1;
  cycles_ = 0;
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    bus_off_[b] = false;
  }
  for (std::size_t i = 0; i < count_; ++i) {
    Drive& d = drives_[i];
    d.status = DriveStatus{};
    d.status.node_id = d.node;
    d.booted = false;
    d.fault_reset_high = false;
  }
  drainAll();  // stale frames from before
  for (std::size_t i = 0; i < count_; ++i) {
    sendOrThrow(drives_[i].bus, cia301::makeNmt(cia301::NmtCommand::kResetNode, drives_[i].node),
                "NMT reset node");
  }
  if (!pumpUntil(config_.cia402.state_timeout_s, [&] {
        for (std::size_t i = 0; i < count_; ++i) {
          if (!drives_[i].booted) {
            return false;
          }
        }
        return true;
      })) {
    std::string missing;
    for (std::size_t i = 0; i < count_; ++i) {
      if (!drives_[i].booted) {
        missing += (missing.empty() ? "" : ", ") + drives_[i].actuator + " (node " +
                   std::to_string(drives_[i].node) + " on " + buses_[drives_[i].bus]->name() + ")";
      }
    }
    throw std::runtime_error("NMT reset: no boot-up message within " +
                             std::to_string(config_.cia402.state_timeout_s) + " s from " + missing);
  }
  for (std::size_t i = 0; i < count_; ++i) {
    configureDrive(drives_[i]);
  }
  for (std::size_t i = 0; i < count_; ++i) {
    sendOrThrow(drives_[i].bus, cia301::makeNmt(cia301::NmtCommand::kStart, drives_[i].node),
                "NMT start");
  }
  enableAll();
  homeDrives();
  // Feedback of the last SYNC is what the first RT read sees.
  for (std::size_t i = 0; i < count_; ++i) {
    drives_[i].status.missing_cycles = 0;
    drives_[i].fresh = true;
  }
  stamp_origin_ns_ = monotonicNs() - static_cast<std::int64_t>(syncs_sent_) * period_ns_;
  started_ = true;
}

void Cia402Hardware::stop() noexcept {
  if (!started_) {
    return;
  }
  tripped_ = true;  // quick stop to every drive, zero torque
  (void)sendCycle(nullptr, false);
  for (std::size_t i = 0; i < count_; ++i) {
    (void)buses_[drives_[i].bus]->trySend(
        cia301::makeNmt(cia301::NmtCommand::kEnterPreOperational, drives_[i].node));
  }
  started_ = false;
}

}  // namespace skillsynth::can
