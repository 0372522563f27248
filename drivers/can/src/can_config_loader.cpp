#include "skillsynth/can/can_config_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include "skillsynth/can/bus_load_report.hpp"
#include "skillsynth/can/cia301.hpp"
#include "skillsynth/hal/joint_types.hpp"
#include "yaml_fields.hpp"

namespace skillsynth::can {
namespace {

using hal::ConfigError;

int lineOf(const YAML::Node& n) {
  return n.Mark().is_null() ? 0 : n.Mark().line + 1;
}

// A map whose keys are checked against an allowed list; every unknown or
// repeated key is an error (a typo must not fall back to a default).
class Section {
 public:
  Section(const std::string& file, const YAML::Node& node, std::string path,
          std::initializer_list<std::string_view> allowed)
      : file_(&file), node_(node), path_(std::move(path)) {
    if (!node_.IsMap()) {
      fail(node_, "must be a map");
    }
    std::set<std::string> seen;
    for (const auto& kv : node_) {
      const auto key = kv.first.as<std::string>();
      bool known = false;
      for (const std::string_view a : allowed) {
        known = known || key == a;
      }
      if (!known) {
        fail(kv.first, childPath(key), "unknown key");
      }
      if (!seen.insert(key).second) {
        fail(kv.first, childPath(key), "given twice");
      }
    }
  }

  [[nodiscard]] std::string childPath(std::string_view key) const {
    return path_ + "." + std::string(key);
  }
  [[nodiscard]] YAML::Node find(std::string_view key) const { return node_[std::string(key)]; }
  [[nodiscard]] YAML::Node require(std::string_view key) const {
    YAML::Node n = find(key);
    if (!n) {
      fail(node_, childPath(key), "missing");
    }
    return n;
  }
  [[noreturn]] void fail(const YAML::Node& at, const std::string& field,
                         const std::string& problem) const {
    throw ConfigError(*file_, lineOf(at), field, problem);
  }
  [[noreturn]] void fail(const YAML::Node& at, const std::string& problem) const {
    fail(at, path_, problem);
  }

  [[nodiscard]] double number(std::string_view key, double fallback, double lo, double hi) const {
    const YAML::Node n = find(key);
    if (!n) {
      return fallback;
    }
    const std::string text = n.IsScalar() ? n.Scalar() : std::string();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end == nullptr || *end != '\0' || errno != 0 || !std::isfinite(v)) {
      fail(n, childPath(key), "must be a number, got '" + text + "'");
    }
    if (v < lo || v > hi) {
      std::ostringstream s;
      s << "must be in [" << lo << ", " << hi << "], got " << v;
      fail(n, childPath(key), s.str());
    }
    return v;
  }
  /// Decimal or 0x-prefixed hexadecimal (CAN identifiers are written in hex).
  [[nodiscard]] std::uint32_t integer(std::string_view key, std::uint32_t fallback,
                                      std::uint32_t lo, std::uint32_t hi) const {
    const YAML::Node n = find(key);
    if (!n) {
      return fallback;
    }
    const std::string text = n.IsScalar() ? n.Scalar() : std::string();
    char* end = nullptr;
    errno = 0;
    const unsigned long v = std::strtoul(text.c_str(), &end, 0);
    if (text.empty() || text[0] == '-' || end == nullptr || *end != '\0' || errno != 0) {
      fail(n, childPath(key),
           "must be a non-negative integer (decimal or 0x hex), got '" + text + "'");
    }
    if (v < lo || v > hi) {
      fail(n, childPath(key),
           "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
               std::to_string(v));
    }
    return static_cast<std::uint32_t>(v);
  }
  [[nodiscard]] std::string text(std::string_view key) const {
    const YAML::Node n = require(key);
    if (!n.IsScalar() || n.Scalar().empty()) {
      fail(n, childPath(key), "must be a non-empty string");
    }
    return n.Scalar();
  }
  [[nodiscard]] const YAML::Node& node() const noexcept { return node_; }
  [[nodiscard]] const std::string& path() const noexcept { return path_; }

 private:
  const std::string* file_;
  YAML::Node node_;
  std::string path_;
};

std::size_t busIndex(const Section& s, std::string_view key, const CanConfig& config) {
  const std::string name = s.text(key);
  for (std::size_t i = 0; i < config.buses.size(); ++i) {
    if (config.buses[i].name == name) {
      return i;
    }
  }
  s.fail(s.find(key), s.childPath(key), "no bus named '" + name + "' in can.buses");
}

void readBuses(const std::string& file, const Section& can, CanConfig& config) {
  const YAML::Node list = can.require("buses");
  if (!list.IsSequence() || list.size() == 0) {
    can.fail(list, can.childPath("buses"), "must be a non-empty list");
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Section b(file, list[i], "can.buses[" + std::to_string(i) + "]",
                    {"name", "interface", "bitrate", "data_bitrate"});
    CanBusConfig bus;
    bus.name = b.text("name");
    bus.interface = b.text("interface");
    if (bus.interface.size() > 15) {
      b.fail(b.find("interface"), b.childPath("interface"),
             "longer than a Linux interface name (15 characters)");
    }
    // ISO 11898-1 classic CAN tops out at 1 Mbit/s; CAN FD data phases go to 8 Mbit/s and beyond.
    bus.bitrate_bit_s = b.number("bitrate", 1'000'000.0, 10'000.0, 1'000'000.0);
    bus.data_bitrate_bit_s = b.number("data_bitrate", 0.0, 0.0, 12'000'000.0);
    if (bus.data_bitrate_bit_s > 0.0 && bus.data_bitrate_bit_s < bus.bitrate_bit_s) {
      b.fail(b.find("data_bitrate"), b.childPath("data_bitrate"),
             "must be 0 (classic CAN) or at least the nominal bitrate");
    }
    bus.line = lineOf(list[i]);
    for (const CanBusConfig& other : config.buses) {
      if (other.name == bus.name) {
        b.fail(b.find("name"), b.childPath("name"), "'" + bus.name + "' given twice");
      }
    }
    config.buses.push_back(bus);
  }
}

void readCia402(const std::string& file, const Section& can, const hal::RobotConfig& robot,
                CanConfig& config) {
  const Section c(file, can.find("cia402"), "can.cia402",
                  {"mode", "controller_node_id", "controller_heartbeat_s", "consumer_heartbeat_s",
                   "drive_heartbeat_s", "feedback_timeout_cycles", "sdo_timeout_s",
                   "state_timeout_s", "drives"});
  Cia402Config& d = config.cia402;
  const double period_s = static_cast<double>(robot.period_ns) * 1e-9;
  if (const YAML::Node m = c.find("mode")) {
    const std::string mode = m.IsScalar() ? m.Scalar() : "";
    if (mode == "torque") {
      d.mode = DriveMode::kCyclicSyncTorque;
    } else if (mode == "position") {
      c.fail(m, c.childPath("mode"),
             "'position' (CSP, mode 8) moves the PD into the drive; the RT loop closes the "
             "loop itself and needs 'torque' (CST, mode 10)");
    } else {
      c.fail(m, c.childPath("mode"), "must be 'torque', got '" + mode + "'");
    }
  }
  d.controller_node_id =
      static_cast<std::uint8_t>(c.integer("controller_node_id", 127, 1, cia301::kMaxNodeId));
  // Heartbeat times are 16-bit milliseconds in 1016h/1017h (CiA 301 7.5.2.33/34).
  d.controller_heartbeat_s = c.number("controller_heartbeat_s", 0.02, 0.001, 65.535);
  d.consumer_heartbeat_s = c.number("consumer_heartbeat_s", 0.05, 0.001, 65.535);
  d.drive_heartbeat_s = c.number("drive_heartbeat_s", 0.1, 0.001, 65.535);
  if (!(d.consumer_heartbeat_s > d.controller_heartbeat_s)) {
    c.fail(c.find("consumer_heartbeat_s") ? c.find("consumer_heartbeat_s") : c.node(),
           c.childPath("consumer_heartbeat_s"),
           "must be longer than controller_heartbeat_s, or every drive stops on jitter");
  }
  if (d.controller_heartbeat_s < period_s) {
    c.fail(c.find("controller_heartbeat_s"), c.childPath("controller_heartbeat_s"),
           "must be at least one period; the RT loop sends it");
  }
  d.feedback_timeout_cycles = c.integer("feedback_timeout_cycles", 3, 1, 1000);
  d.sdo_timeout_s = c.number("sdo_timeout_s", 0.1, 0.001, 10.0);
  d.state_timeout_s = c.number("state_timeout_s", 0.5, 0.001, 60.0);

  const YAML::Node list = c.require("drives");
  if (!list.IsSequence()) {
    c.fail(list, c.childPath("drives"), "must be a list");
  }
  d.drives.assign(robot.actuators.size(), Cia402DriveConfig{});
  std::vector<bool> seen(robot.actuators.size(), false);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Section e(file, list[i], "can.cia402.drives[" + std::to_string(i) + "]",
                    {"actuator", "node_id", "bus"});
    const std::string actuator = e.text("actuator");
    std::size_t index = robot.actuators.size();
    for (std::size_t a = 0; a < robot.actuators.size(); ++a) {
      if (robot.actuators[a].name == actuator) {
        index = a;
      }
    }
    if (index == robot.actuators.size()) {
      e.fail(e.find("actuator"), e.childPath("actuator"), "'" + actuator + "' is no actuator");
    }
    if (seen[index]) {
      e.fail(e.find("actuator"), e.childPath("actuator"), "'" + actuator + "' has two drives");
    }
    seen[index] = true;
    Cia402DriveConfig drive;
    drive.actuator = actuator;
    drive.actuator_index = index;
    drive.node_id = static_cast<std::uint8_t>(e.integer("node_id", 0, 1, cia301::kMaxNodeId));
    if (!e.find("node_id")) {
      (void)e.require("node_id");
    }
    drive.bus_index = busIndex(e, "bus", config);
    for (const Cia402DriveConfig& other : d.drives) {
      if (!other.actuator.empty() && other.bus_index == drive.bus_index &&
          other.node_id == drive.node_id) {
        e.fail(e.find("node_id"), e.childPath("node_id"),
               "node " + std::to_string(drive.node_id) + " already used by " + other.actuator +
                   " on this bus");
      }
    }
    if (drive.node_id == d.controller_node_id) {
      e.fail(e.find("node_id"), e.childPath("node_id"), "is the controller's node id");
    }
    d.drives[index] = drive;
  }
  for (std::size_t a = 0; a < robot.actuators.size(); ++a) {
    if (!seen[a]) {
      c.fail(list, c.childPath("drives"),
             "actuator '" + robot.actuators[a].name + "' has no drive");
    }
  }
}

void readPacked(const std::string& file, const Section& can, const hal::RobotConfig& robot,
                CanConfig& config) {
  const Section p(file, can.find("packed"), "can.packed",
                  {"bus", "command_base_id", "feedback_base_id", "current_base_id", "command_scale",
                   "position_scale_rad", "current_scale_a", "feedback_timeout_cycles"});
  PackedHandConfig& h = config.packed;
  h.bus_index = busIndex(p, "bus", config);
  (void)p.require("command_base_id");
  (void)p.require("feedback_base_id");
  h.command_base_id = p.integer("command_base_id", 0, 1, 0x7FF);
  h.feedback_base_id = p.integer("feedback_base_id", 0, 1, 0x7FF);
  h.current_base_id = p.integer("current_base_id", 0, 0, 0x7FF);
  h.command_scale = p.number("command_scale", 1.0, 1e-12, 1e9);
  h.position_scale_rad = p.number("position_scale_rad", 1e-4, 1e-12, 1.0);
  h.current_scale_a = p.number("current_scale_a", 1e-4, 1e-12, 1e3);
  h.feedback_timeout_cycles = p.integer("feedback_timeout_cycles", 3, 1, 1000);
  const auto frames = static_cast<std::uint32_t>((robot.actuators.size() + 3) / 4);
  const auto overlaps = [frames](std::uint32_t a, std::uint32_t b) {
    return a != 0 && b != 0 && a < b + frames && b < a + frames;
  };
  if (overlaps(h.command_base_id, h.feedback_base_id) ||
      overlaps(h.command_base_id, h.current_base_id) ||
      overlaps(h.feedback_base_id, h.current_base_id)) {
    p.fail(p.node(), "the id ranges (" + std::to_string(frames) +
                         " frames each) of command, feedback and current overlap");
  }
  if (h.command_base_id + frames - 1 > 0x7FF || h.feedback_base_id + frames - 1 > 0x7FF ||
      (h.current_base_id != 0 && h.current_base_id + frames - 1 > 0x7FF)) {
    p.fail(p.node(), "an id range runs past 0x7FF");
  }
  // The feedback must cover every position within the limits.
  for (const hal::ActuatorConfig& a : robot.actuators) {
    const double reach = 32767.0 * h.position_scale_rad;
    if (std::abs(a.limits.position_min_rad) > reach ||
        std::abs(a.limits.position_max_rad) > reach) {
      p.fail(p.find("position_scale_rad"), p.childPath("position_scale_rad"),
             "int16 feedback reaches +-" + std::to_string(reach) +
                 " rad, less than the limits of " + a.name);
    }
  }
}

CanConfig parse(const std::string& file, const YAML::Node& document,
                const hal::RobotConfig& robot) {
  if (!document.IsMap() || !document["can"]) {
    throw ConfigError(file, 0, "can", "missing: this robot description has no CAN set-up");
  }
  const Section can(file, document["can"], "can", {"max_bus_load", "buses", "cia402", "packed"});
  CanConfig config;
  config.source_file = file;
  config.max_bus_load = can.number("max_bus_load", 0.7, 0.01, 1.0);
  readBuses(file, can, config);
  config.has_cia402 = static_cast<bool>(can.find("cia402"));
  config.has_packed = static_cast<bool>(can.find("packed"));
  if (config.has_cia402 == config.has_packed) {
    can.fail(can.node(), "give exactly one of cia402 (joint drives) and packed (hand frames)");
  }
  if (robot.actuators.size() > hal::kMaxJoints) {
    can.fail(can.node(), "more actuators than the RT side holds");
  }
  if (config.has_cia402) {
    readCia402(file, can, robot, config);
  } else {
    readPacked(file, can, robot, config);
  }
  for (const BusLoadReport& r : busLoadReports(config, robot)) {
    if (r.load.load > config.max_bus_load) {
      int line = 0;
      for (const CanBusConfig& b : config.buses) {
        line = b.name == r.bus ? b.line : line;
      }
      std::ostringstream s;
      s << describe(r) << ": above can.max_bus_load " << config.max_bus_load
        << " (spread the drives over more buses, raise the bitrate or lengthen the period)";
      throw ConfigError(file, line, "can.buses", s.str());
    }
  }
  return config;
}

}  // namespace

CanConfig loadCanConfigFromString(std::string_view text, const std::string& name,
                                  const hal::RobotConfig& robot) {
  const YAML::Node document = hal::detail::parseDocument(text, name);
  try {
    return parse(name, document, robot);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name, e.mark.is_null() ? 0 : e.mark.line + 1, "can", e.msg);
  }
}

CanConfig loadCanConfig(const std::filesystem::path& path, const hal::RobotConfig& robot) {
  return loadCanConfigFromString(hal::detail::readConfigFile(path), path.string(), robot);
}

}  // namespace skillsynth::can
