#include "skillsynth/drivers/daq/daq_config_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <optional>

// The HAL's typed YAML reads (file:line: field: problem, unknown keys refused),
// shared rather than written again; see drivers/daq/CMakeLists.txt.
#include "yaml_fields.hpp"

namespace skillsynth::drivers::daq {
namespace {

using hal::ConfigError;
using hal::detail::Field;
using hal::detail::joinPath;
using hal::detail::MapView;
using hal::detail::YamlContext;

// comedi's CR_PACK keeps 16 bits of channel and 8 of range.
constexpr std::int64_t kMaxChannel = 0xFFFF;
constexpr std::int64_t kMaxRange = 0xFF;
constexpr std::int64_t kMaxSubdevice = 255;
// INSN_BITS addresses the first 32 channels of a DIO subdevice in one word.
constexpr std::int64_t kMaxWatchdogChannel = 31;

std::string where(const YamlContext& ctx, const Field& f) {
  const int line = f.line > 0 ? f.line : YamlContext::lineOf(f.node);
  return ctx.file() + ':' + std::to_string(line);
}

std::string text(const YamlContext& ctx, const Field& f, std::string_view what) {
  if (!f.node.IsScalar() || f.node.Scalar().empty()) {
    ctx.fail(f, std::string("expected ") + std::string(what));
  }
  return f.node.Scalar();
}

Aref readAref(const YamlContext& ctx, const Field& f) {
  const std::string s = text(ctx, f, "ground, common, differential or other");
  if (s == "ground") {
    return Aref::kGround;
  }
  if (s == "common") {
    return Aref::kCommon;
  }
  if (s == "differential") {
    return Aref::kDifferential;
  }
  if (s == "other") {
    return Aref::kOther;
  }
  ctx.fail(f, "must be ground, common, differential or other, got '" + s + "'");
}

std::vector<DaqDeviceConfig> readDevices(const YamlContext& ctx, const MapView& root) {
  const Field list = root.require("devices");
  ctx.requireSequence(list);
  if (list.node.size() == 0) {
    ctx.fail(list, "must list at least one device");
  }
  std::vector<DaqDeviceConfig> devices;
  for (std::size_t i = 0; i < list.node.size(); ++i) {
    const Field entry{list.node[i], list.path + '[' + std::to_string(i) + ']'};
    const MapView view(ctx, entry, {"name", "path"});
    DaqDeviceConfig d;
    const Field name = view.require("name");
    d.name = ctx.identifier(name);
    d.path = text(ctx, view.require("path"), "a device path such as /dev/comedi0");
    for (const DaqDeviceConfig& other : devices) {
      if (other.name == d.name) {
        ctx.fail(name, "duplicate device name '" + d.name + "'");
      }
      if (other.path == d.path) {
        ctx.fail(view.require("path"), "device " + d.path + " is listed twice");
      }
    }
    devices.push_back(std::move(d));
  }
  return devices;
}

// Which keys a channel (and its group's defaults) may carry.
struct GroupKind {
  bool analog;  // range and aref apply
};

// A key looked up in the channel entry first, then in the group.
std::optional<Field> layered(const MapView& entry, const MapView& group, std::string_view key) {
  if (auto f = entry.find(key)) {
    return f;
  }
  return group.find(key);
}

Field requireLayered(const YamlContext& ctx, const MapView& entry, const MapView& group,
                     std::string_view key) {
  if (auto f = layered(entry, group, key)) {
    return *f;
  }
  ctx.fail(entry.line(), entry.childPath(key),
           "missing (give it in the entry or for the whole " + group.path() + ")");
}

std::size_t deviceIndex(const YamlContext& ctx, const Field& f,
                        const std::vector<DaqDeviceConfig>& devices) {
  const std::string name = ctx.identifier(f);
  for (std::size_t i = 0; i < devices.size(); ++i) {
    if (devices[i].name == name) {
      return i;
    }
  }
  ctx.fail(f, "no device named '" + name + "' in devices");
}

ChannelRef readChannel(const YamlContext& ctx, const MapView& entry, const MapView& group,
                       GroupKind kind, const std::vector<DaqDeviceConfig>& devices) {
  ChannelRef c;
  c.device = deviceIndex(ctx, requireLayered(ctx, entry, group, "device"), devices);
  c.subdevice = static_cast<unsigned>(
      ctx.integer(requireLayered(ctx, entry, group, "subdevice"), 0, kMaxSubdevice));
  const Field channel = entry.require("channel");
  c.channel = static_cast<unsigned>(ctx.integer(channel, 0, kMaxChannel));
  if (kind.analog) {
    c.range = static_cast<unsigned>(
        ctx.integer(requireLayered(ctx, entry, group, "range"), 0, kMaxRange));
    c.aref = readAref(ctx, requireLayered(ctx, entry, group, "aref"));
  }
  c.where = where(ctx, channel);
  return c;
}

// One of counters/adc/dac: a channel per actuator, found by its joint name.
std::vector<ChannelRef> readGroup(const YamlContext& ctx, const MapView& root, std::string_view key,
                                  GroupKind kind, std::vector<std::string_view> extra_keys,
                                  const std::vector<DaqDeviceConfig>& devices,
                                  const hal::RobotConfig& robot,
                                  std::optional<MapView>& group_out) {
  const Field group_field = root.require(key);
  std::vector<std::string_view> group_keys{"device", "subdevice", "channels"};
  std::vector<std::string_view> entry_keys{"joint", "device", "subdevice", "channel"};
  if (kind.analog) {
    for (const std::string_view k : {"range", "aref"}) {
      group_keys.push_back(k);
      entry_keys.push_back(k);
    }
  }
  group_keys.insert(group_keys.end(), extra_keys.begin(), extra_keys.end());
  group_out.emplace(ctx, group_field, group_keys);
  const MapView& group = *group_out;
  const Field list = group.require("channels");
  ctx.requireSequence(list);

  const std::size_t n = robot.actuators.size();
  std::vector<std::optional<ChannelRef>> by_actuator(n);
  for (std::size_t i = 0; i < list.node.size(); ++i) {
    const Field entry_field{list.node[i], list.path + '[' + std::to_string(i) + ']'};
    const MapView entry(ctx, entry_field, entry_keys);
    const Field joint = entry.require("joint");
    const std::string name = ctx.identifier(joint);
    const auto it = std::find_if(robot.actuators.begin(), robot.actuators.end(),
                                 [&](const hal::ActuatorConfig& a) { return a.name == name; });
    if (it == robot.actuators.end()) {
      ctx.fail(joint, "'" + name + "' is not an actuator of " + robot.name);
    }
    const auto a = static_cast<std::size_t>(it - robot.actuators.begin());
    if (by_actuator[a]) {
      ctx.fail(joint,
               "actuator '" + name + "' is listed twice (first at " + by_actuator[a]->where + ")");
    }
    by_actuator[a] = readChannel(ctx, entry, group, kind, devices);
  }
  std::vector<ChannelRef> out;
  for (std::size_t a = 0; a < n; ++a) {
    if (!by_actuator[a]) {
      ctx.fail(list, "no channel for actuator '" + robot.actuators[a].name + "'");
    }
    out.push_back(std::move(*by_actuator[a]));
  }
  return out;
}

void checkNoSharedChannel(const YamlContext& ctx, const DaqConfig& c) {
  struct Use {
    const ChannelRef* ref;
    std::string what;
  };
  std::vector<Use> uses;
  const auto add = [&](const std::vector<ChannelRef>& list, const char* what) {
    for (const ChannelRef& r : list) {
      uses.push_back({&r, what});
    }
  };
  add(c.counters, "counter");
  add(c.adc, "A/D");
  add(c.dac, "D/A");
  if (c.watchdog) {
    uses.push_back({&*c.watchdog, "watchdog"});
  }
  for (std::size_t i = 0; i < uses.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      const ChannelRef& a = *uses[i].ref;
      const ChannelRef& b = *uses[j].ref;
      if (a.device == b.device && a.subdevice == b.subdevice && a.channel == b.channel) {
        throw ConfigError(ctx.file(), 0, "",
                          uses[i].what + " channel at " + a.where + " (" +
                              c.devices[a.device].path + " subdevice " +
                              std::to_string(a.subdevice) + " channel " +
                              std::to_string(a.channel) + ") is already the " + uses[j].what +
                              " channel at " + b.where);
      }
    }
  }
}

DaqConfig parse(const YamlContext& ctx, const Field& section, const hal::RobotConfig& robot) {
  const MapView root(ctx, section, {"devices", "counters", "adc", "dac", "watchdog"});
  DaqConfig c;
  c.source_file = ctx.file();
  c.devices = readDevices(ctx, root);

  std::optional<MapView> counters;
  c.counters =
      readGroup(ctx, root, "counters", GroupKind{false}, {"mode"}, c.devices, robot, counters);
  const Field mode = counters->require("mode");
  if (text(ctx, mode, "a counter mode") != "quadrature_x4") {
    ctx.fail(mode, "must be quadrature_x4 (the only mode the Gifu encoders use), got '" +
                       mode.node.Scalar() + "'");
  }
  c.counter_mode = CounterMode::kQuadratureX4;

  std::optional<MapView> adc;
  c.adc = readGroup(ctx, root, "adc", GroupKind{true}, {}, c.devices, robot, adc);
  std::optional<MapView> dac;
  c.dac = readGroup(ctx, root, "dac", GroupKind{true}, {"safe_v"}, c.devices, robot, dac);
  const Field safe = dac->require("safe_v");
  c.safe_v = ctx.number(safe);
  for (std::size_t a = 0; a < robot.actuators.size(); ++a) {
    const hal::OutputConfig& out = robot.actuators[a].output;
    if (c.safe_v < out.min || c.safe_v > out.max) {
      ctx.fail(safe, "is outside actuator '" + robot.actuators[a].name + "' output range [" +
                         std::to_string(out.min) + ", " + std::to_string(out.max) + "] V");
    }
  }

  if (const std::optional<Field> w = root.find("watchdog")) {
    const MapView view(ctx, *w, {"device", "subdevice", "channel"});
    ChannelRef r;
    r.device = deviceIndex(ctx, view.require("device"), c.devices);
    r.subdevice = static_cast<unsigned>(ctx.integer(view.require("subdevice"), 0, kMaxSubdevice));
    const Field channel = view.require("channel");
    r.channel = static_cast<unsigned>(ctx.integer(channel, 0, kMaxWatchdogChannel));
    r.where = where(ctx, channel);
    c.watchdog = std::move(r);
  }
  checkNoSharedChannel(ctx, c);
  return c;
}

DaqConfig parseGuarded(const YamlContext& ctx, const Field& section,
                       const hal::RobotConfig& robot) {
  try {
    return parse(ctx, section, robot);
  } catch (const YAML::Exception& e) {  // not expected: every access is checked first
    throw ConfigError(ctx.file(), e.mark.is_null() ? 0 : e.mark.line + 1, "", e.msg);
  }
}

}  // namespace

DaqConfig loadDaqConfigFromString(std::string_view text, const std::string& name_for_messages,
                                  const hal::RobotConfig& robot) {
  const YamlContext ctx(name_for_messages);
  return parseGuarded(ctx, Field{hal::detail::parseDocument(text, name_for_messages), ""}, robot);
}

DaqConfig loadDaqConfig(const hal::RobotConfig& robot) {
  const std::filesystem::path robot_file = robot.source_file;
  const YamlContext robot_ctx(robot_file.string());
  const YAML::Node document =
      hal::detail::parseDocument(hal::detail::readConfigFile(robot_file), robot_file.string());
  const YAML::Node section = document.IsMap() ? document["daq"] : YAML::Node();
  if (!section.IsDefined() || section.IsNull()) {
    throw ConfigError(robot_file.string(), 0, "daq",
                      "missing: the DAQ backend needs the board layout (a `daq:` section or "
                      "`daq: FILE.yaml`, see drivers/daq/README.md)");
  }
  if (section.IsScalar()) {
    const std::filesystem::path included = robot_file.parent_path() / section.Scalar();
    return loadDaqConfigFromString(hal::detail::readConfigFile(included), included.string(), robot);
  }
  return parseGuarded(robot_ctx, Field{section, "daq", YamlContext::lineOf(section)}, robot);
}

}  // namespace skillsynth::drivers::daq
