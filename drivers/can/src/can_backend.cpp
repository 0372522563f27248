#include "skillsynth/can/can_backend.hpp"

#include <stdexcept>

#include "skillsynth/can/cia301.hpp"
#include "skillsynth/can/socketcan/socketcan_bus.hpp"

namespace skillsynth::can {

CanBackend::CanBackend(const hal::RobotConfig& robot, const CanConfig& config,
                       std::vector<std::unique_ptr<CanBus>> buses)
    : buses_(std::move(buses)) {
  std::vector<CanBus*> raw;
  for (const auto& b : buses_) {
    raw.push_back(b.get());
  }
  if (config.has_cia402) {
    cia402_ = std::make_unique<Cia402Hardware>(robot, config, raw);
  } else {
    packed_ = std::make_unique<PackedHandHardware>(robot, config, *raw.at(config.packed.bus_index));
  }
}

CanBusOptions CanBackend::controllerOptions(const CanConfig& config, std::size_t /*bus*/) {
  CanBusOptions o;
  o.fd = false;
  o.error_frames = true;
  if (config.has_cia402) {
    // TPDO1, EMCY, SDO responses and heartbeats of nodes 1..127 (id & 0x780 == base);
    // EMCY's range 0x081..0x0FF shares its mask with SYNC (0x080), which the
    // decoders tell apart.
    for (const std::uint32_t base : {cia301::kTpdo1Base, cia301::kEmcyBase,
                                     cia301::kSdoResponseBase, cia301::kHeartbeatBase}) {
      o.filters.push_back({base, 0x780});
    }
  } else {
    const PackedHandConfig& p = config.packed;
    for (const std::uint32_t base : {p.feedback_base_id, p.current_base_id}) {
      if (base != 0) {
        for (std::uint32_t k = 0; k < hal::kMaxJoints / 4; ++k) {
          o.filters.push_back({base + k, 0x7FF});
        }
      }
    }
  }
  return o;
}

std::unique_ptr<CanBackend> CanBackend::openSocketCan(const hal::RobotConfig& robot,
                                                      const CanConfig& config,
                                                      const std::vector<std::string>& interfaces) {
  if (!interfaces.empty() && interfaces.size() != config.buses.size()) {
    throw std::runtime_error(std::to_string(interfaces.size()) + " interfaces given for " +
                             std::to_string(config.buses.size()) + " buses in " +
                             config.source_file);
  }
  std::vector<std::unique_ptr<CanBus>> buses;
  for (std::size_t b = 0; b < config.buses.size(); ++b) {
    const std::string& iface = interfaces.empty() ? config.buses[b].interface : interfaces[b];
    buses.push_back(std::make_unique<SocketCanBus>(iface, controllerOptions(config, b)));
  }
  return std::make_unique<CanBackend>(robot, config, std::move(buses));
}

hal::HardwareInterface& CanBackend::hardware() noexcept {
  if (cia402_) {
    return *cia402_;
  }
  return *packed_;
}

std::string CanBackend::faultReport() const {
  return cia402_ ? cia402_->faultReport() : packed_->faultReport();
}

}  // namespace skillsynth::can
