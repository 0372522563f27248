#include "skillsynth/can/bus_load_report.hpp"

#include <cmath>
#include <sstream>

#include "skillsynth/can/packed_frames.hpp"

namespace skillsynth::can {

std::vector<BusLoadReport> busLoadReports(const CanConfig& config, const hal::RobotConfig& robot) {
  const double period_s = static_cast<double>(robot.period_ns) * 1e-9;
  std::vector<BusLoadReport> reports;
  for (const CanBusConfig& bus : config.buses) {
    BusLoadReport r;
    r.bus = bus.name;
    r.interface = bus.interface;
    r.timing = BusTiming{bus.bitrate_bit_s, bus.data_bitrate_bit_s, period_s};
    reports.push_back(r);
  }
  if (config.has_cia402) {
    const Cia402Config& c = config.cia402;
    std::vector<std::uint32_t> drives(config.buses.size(), 0);
    for (const Cia402DriveConfig& d : c.drives) {
      ++drives[d.bus_index];
    }
    for (std::size_t b = 0; b < reports.size(); ++b) {
      if (drives[b] == 0) {
        continue;
      }
      auto& f = reports[b].frames;
      f.push_back({"SYNC", 0, 1, 1.0});
      f.push_back({"RPDO1 (controlword, target)", rxPdo1Length(c.mode), drives[b], 1.0});
      f.push_back({"TPDO1 (statusword, position, current)", kTxPdo1Length, drives[b], 1.0});
      f.push_back({"drive heartbeat", 1, drives[b], c.drive_heartbeat_s / period_s});
      f.push_back({"controller heartbeat", 1, 1, c.controller_heartbeat_s / period_s});
    }
  }
  if (config.has_packed) {
    const PackedHandConfig& p = config.packed;
    const auto frames = static_cast<std::uint32_t>((robot.actuators.size() + 3) / 4);
    auto& f = reports[p.bus_index].frames;
    f.push_back({"packed command", kPackedFrameLength, frames, 1.0});
    f.push_back({"packed position feedback", kPackedFrameLength, frames, 1.0});
    if (p.current_base_id != 0) {
      f.push_back({"packed current feedback", kPackedFrameLength, frames, 1.0});
    }
  }
  for (BusLoadReport& r : reports) {
    r.load = computeBusLoad(r.frames, r.timing);
  }
  return reports;
}

std::string describe(const BusLoadReport& r) {
  std::ostringstream s;
  s << "bus " << r.bus << " (" << r.interface << "): worst-case load "
    << std::round(r.load.load * 1000.0) / 1000.0 << ", "
    << std::round(r.load.bits_per_cycle * 10.0) / 10.0 << " bits per " << r.timing.period_s * 1e3
    << " ms cycle at " << static_cast<long long>(std::llround(r.timing.bitrate_bit_s)) << " bit/s";
  return s.str();
}

}  // namespace skillsynth::can
