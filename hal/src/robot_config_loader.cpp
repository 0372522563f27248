#include "skillsynth/hal/robot_config_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "robot_config_schema.hpp"
#include "skillsynth/base/device_codes.hpp"
#include "skillsynth/hal/conversions.hpp"
#include "skillsynth/hal/joint_types.hpp"
#include "yaml_fields.hpp"

namespace skillsynth::hal {
namespace {

// Field, MapView, YamlContext (yaml_fields.hpp) and the schema tables
// (robot_config_schema.hpp).
using namespace detail;

// A section looked up in the actuator first, then in actuator_defaults.
class Layered {
 public:
  Layered(const YamlContext& ctx, std::optional<MapView> own, std::optional<MapView> defaults,
          int missing_line, std::string own_path, bool has_defaults_section)
      : ctx_(&ctx),
        own_(std::move(own)),
        defaults_(std::move(defaults)),
        missing_line_(missing_line),
        own_path_(std::move(own_path)),
        has_defaults_section_(has_defaults_section) {}

  [[nodiscard]] std::optional<Field> find(std::string_view key) const {
    if (own_) {
      if (auto f = own_->find(key)) {
        return f;
      }
    }
    if (defaults_) {
      return defaults_->find(key);
    }
    return std::nullopt;
  }

  /// The field that was used for `key` (for cross-field checks); fails if absent.
  [[nodiscard]] Field at(std::string_view key) const {
    std::optional<Field> f = find(key);
    if (!f) {
      failMissing(key);
    }
    return *f;
  }

  [[noreturn]] void failMissing(std::string_view key) const {
    ctx_->fail(
        missing_line_, joinPath(own_path_, key),
        has_defaults_section_ ? "missing (give it here or in actuator_defaults)" : "missing");
  }

 private:
  const YamlContext* ctx_;
  std::optional<MapView> own_;
  std::optional<MapView> defaults_;
  int missing_line_;
  std::string own_path_;
  bool has_defaults_section_;
};

template <typename S, std::size_t N>
S readSection(const YamlContext& ctx, const std::array<FieldSpec<S>, N>& specs,
              const Layered& layers, S out = S{}) {
  for (const auto& spec : specs) {
    if (const std::optional<Field> f = layers.find(spec.key)) {
      spec.read(ctx, *f, out);
    } else if (spec.required) {
      layers.failMissing(spec.key);
    }
  }
  return out;
}

template <typename S, std::size_t N>
std::optional<MapView> subMap(const YamlContext& ctx, const std::optional<MapView>& parent,
                              std::string_view key, const std::array<FieldSpec<S>, N>& specs) {
  if (!parent) {
    return std::nullopt;
  }
  if (const std::optional<Field> f = parent->find(key)) {
    return MapView(ctx, *f, keysOf(specs));
  }
  return std::nullopt;
}

std::string formatValue(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Checks within one actuator that single fields cannot express.
void checkActuator(const YamlContext& ctx, const ActuatorConfig& a, const Layered& adc,
                   const Layered& output, const Layered& limits, double period_s) {
  if (!(a.adc.volts_max > a.adc.volts_min)) {
    ctx.fail(adc.at("volts_max"),
             "must be greater than volts_min (" + formatValue(a.adc.volts_min) + ")");
  }
  if (!(a.output.max > a.output.min)) {
    ctx.fail(output.at("max"), "must be greater than min (" + formatValue(a.output.min) + ")");
  }
  // FAULT and ESTOP write zero: zero must be inside the output range.
  if (a.output.min > 0.0) {
    ctx.fail(output.at("min"), "must be <= 0 so that a zero output is possible");
  }
  if (a.output.max < 0.0) {
    ctx.fail(output.at("max"), "must be >= 0 so that a zero output is possible");
  }
  if (!(a.limits.position_max_rad > a.limits.position_min_rad)) {
    ctx.fail(limits.at("position_max_rad"), "must be greater than position_min_rad (" +
                                                formatValue(a.limits.position_min_rad) + ")");
  }
  // A current the loop may command must be measurable; otherwise ADC
  // saturation (a fault) would be normal operation.
  const std::int32_t top = base::adcTopCode(a.adc.bits);
  const double adc_lo_a = currentFromAdcCode(a.adc, 0);
  const double adc_hi_a = currentFromAdcCode(a.adc, top);
  if (!(a.limits.current_max_a < adc_hi_a && -a.limits.current_max_a > adc_lo_a)) {
    ctx.fail(limits.at("current_max_a"), "exceeds what the A/D channel measures (" +
                                             formatValue(adc_lo_a) + " .. " +
                                             formatValue(adc_hi_a) + " A)");
  }
  // At start-up the decoder reads the raw counter as a signed count around
  // offset_rad: every angle within the limits must be representable.
  const EncoderDecoder decoder(a.encoder);
  const double rad_per_count = std::abs(decoder.radPerCount());
  const double half_range = std::ldexp(1.0, static_cast<int>(a.encoder.counter_bits) - 1);
  const std::string bits = std::to_string(a.encoder.counter_bits);
  for (const std::string_view key : {"position_min_rad", "position_max_rad"}) {
    const double q =
        key == "position_min_rad" ? a.limits.position_min_rad : a.limits.position_max_rad;
    const double counts = std::abs(q - a.encoder.offset_rad) / rad_per_count;
    if (!(counts < half_range)) {
      ctx.fail(limits.at(key), "is " + formatValue(std::round(counts)) +
                                   " counts from encoder.offset_rad, beyond the " + bits +
                                   "-bit counter's signed range (" + formatValue(half_range - 1.0) +
                                   ")");
    }
  }
  // Unwrapping needs less than half the counter range per cycle; keep a 2x
  // margin at the velocity limit.
  const double counts_per_cycle = a.limits.velocity_max_rad_s * period_s / rad_per_count;
  if (!(counts_per_cycle < half_range / 2.0)) {
    ctx.fail(limits.at("velocity_max_rad_s"),
             "moves " + formatValue(std::round(counts_per_cycle)) +
                 " counts per period, too close to half the " + bits +
                 "-bit counter range for unwrapping (check encoder resolution and counter_bits)");
  }
}

// Homing rules that single fields cannot express. The stuck-encoder check
// stays armed while homing (a pressed stop must not look like a stuck
// encoder), so the push must stay below its current; the back-off must land
// inside the limits, where the position check applies again.
void checkHoming(const YamlContext& ctx, const ActuatorConfig& a, const Layered& homing,
                 const SafetyConfig& safety) {
  const HomingConfig& h = a.homing;
  if (h.method != HomingMethod::kHardStop) {
    return;
  }
  const double stuck_a = safety.stuck_encoder_current_a > 0.0 ? safety.stuck_encoder_current_a
                                                              : 0.5 * a.limits.current_max_a;
  if (!(h.current_limit_a < stuck_a)) {
    ctx.fail(homing.at("current_limit_a"),
             "must be below the stuck-encoder current (" + formatValue(stuck_a) +
                 " A, safety.stuck_encoder_current_a): a joint pressed on its stop does not move");
  }
  if (!(h.current_limit_a <= a.limits.current_max_a)) {
    ctx.fail(homing.at("current_limit_a"),
             "must be at most limits.current_max_a (" + formatValue(a.limits.current_max_a) + ")");
  }
  if (!(h.stop_current_a < h.current_limit_a)) {
    ctx.fail(homing.at("stop_current_a"), "must be below current_limit_a (" +
                                              formatValue(h.current_limit_a) +
                                              "): the push on the stop must reach it");
  }
  if (!(h.speed_rad_s <= a.limits.velocity_max_rad_s)) {
    ctx.fail(homing.at("speed_rad_s"), "must be at most limits.velocity_max_rad_s (" +
                                           formatValue(a.limits.velocity_max_rad_s) + ")");
  }
  if (!(h.stop_velocity_rad_s < h.speed_rad_s)) {
    ctx.fail(homing.at("stop_velocity_rad_s"),
             "must be below speed_rad_s (" + formatValue(h.speed_rad_s) + ")");
  }
  if (!(h.min_travel_rad < h.max_travel_rad)) {
    ctx.fail(homing.at("min_travel_rad"),
             "must be below max_travel_rad (" + formatValue(h.max_travel_rad) + ")");
  }
  const double home_rad = h.stop_angle_rad - h.direction * h.backoff_rad;
  if (!(home_rad >= a.limits.position_min_rad && home_rad <= a.limits.position_max_rad)) {
    ctx.fail(homing.at("backoff_rad"), "leaves the joint at " + formatValue(home_rad) +
                                           " rad (stop_angle_rad - direction x " +
                                           "backoff_rad), outside the position limits " +
                                           formatValue(a.limits.position_min_rad) + " .. " +
                                           formatValue(a.limits.position_max_rad));
  }
}

struct DefaultsMaps {
  bool present = false;
  YAML::Node node;
  std::optional<MapView> maps[7];  // in kActuatorSections order
};

template <typename S, std::size_t N>
void validateDefaultValues(const YamlContext& ctx, const std::optional<MapView>& map,
                           const std::array<FieldSpec<S>, N>& specs) {
  if (!map) {
    return;
  }
  S scratch{};
  for (const auto& spec : specs) {
    if (const std::optional<Field> f = map->find(spec.key)) {
      spec.read(ctx, *f, scratch);
    }
  }
}

DefaultsMaps readDefaults(const YamlContext& ctx, const MapView& root) {
  DefaultsMaps d;
  const std::optional<Field> f = root.find("actuator_defaults");
  if (!f) {
    return d;
  }
  d.present = true;
  d.node = f->node;
  const std::optional<MapView> view = MapView(ctx, *f, kActuatorSections);
  d.maps[0] = subMap(ctx, view, "encoder", kEncoderFields);
  d.maps[1] = subMap(ctx, view, "adc", kAdcFields);
  d.maps[2] = subMap(ctx, view, "output", kOutputFields);
  d.maps[3] = subMap(ctx, view, "limits", kLimitsFields);
  d.maps[4] = subMap(ctx, view, "gains", kGainsFields);
  d.maps[5] = subMap(ctx, view, "plant", kPlantFields);
  d.maps[6] = subMap(ctx, view, "homing", kHomingFields);
  // Each default value is checked on its own even if every actuator overrides it.
  validateDefaultValues(ctx, d.maps[0], kEncoderFields);
  validateDefaultValues(ctx, d.maps[1], kAdcFields);
  validateDefaultValues(ctx, d.maps[2], kOutputFields);
  validateDefaultValues(ctx, d.maps[3], kLimitsFields);
  validateDefaultValues(ctx, d.maps[4], kGainsFields);
  validateDefaultValues(ctx, d.maps[5], kPlantFields);
  validateDefaultValues(ctx, d.maps[6], kHomingFields);
  return d;
}

struct ReadActuator {
  ActuatorConfig config;
  Field name;  // where the name is, for duplicate-name messages
};

ReadActuator readActuator(const YamlContext& ctx, const Field& entry, const DefaultsMaps& defaults,
                          double period_s, const SafetyConfig& safety) {
  const std::optional<MapView> view = MapView(ctx, entry, actuatorKeys());
  const Field name = view->require("name");
  ActuatorConfig a;
  a.name = ctx.identifier(name);

  const auto layered = [&](std::size_t index, std::string_view key, std::optional<MapView> own) {
    const int missing_line = own ? own->line() : view->line();
    return Layered(ctx, std::move(own), defaults.maps[index], missing_line, view->childPath(key),
                   defaults.present);
  };
  const Layered encoder = layered(0, "encoder", subMap(ctx, view, "encoder", kEncoderFields));
  const Layered adc = layered(1, "adc", subMap(ctx, view, "adc", kAdcFields));
  const Layered output = layered(2, "output", subMap(ctx, view, "output", kOutputFields));
  const Layered limits = layered(3, "limits", subMap(ctx, view, "limits", kLimitsFields));
  const Layered gains = layered(4, "gains", subMap(ctx, view, "gains", kGainsFields));
  const Layered plant = layered(5, "plant", subMap(ctx, view, "plant", kPlantFields));
  const std::optional<MapView> own_homing = subMap(ctx, view, "homing", kHomingFields);
  const bool has_homing = own_homing.has_value() || defaults.maps[6].has_value();
  const Layered homing = layered(6, "homing", own_homing);

  a.encoder = readSection(ctx, kEncoderFields, encoder);
  a.adc = readSection(ctx, kAdcFields, adc);
  a.output = readSection(ctx, kOutputFields, output);
  a.limits = readSection(ctx, kLimitsFields, limits);
  a.gains = readSection(ctx, kGainsFields, gains);
  a.plant = readSection(ctx, kPlantFields, plant);
  checkActuator(ctx, a, adc, output, limits, period_s);
  if (has_homing) {  // no section at all: method none
    a.homing = readSection(ctx, kHomingFields, homing);
    checkHoming(ctx, a, homing, safety);
  }
  return {std::move(a), name};
}

std::string indexPath(const std::string& list, std::size_t i) {
  return list + '[' + std::to_string(i) + ']';
}

std::vector<ActuatorConfig> readActuators(const YamlContext& ctx, const MapView& root,
                                          const DefaultsMaps& defaults, double period_s,
                                          const SafetyConfig& safety) {
  const Field list = root.require("actuators");
  ctx.requireSequence(list);
  if (list.node.size() < 1 || list.node.size() > kMaxJoints) {
    ctx.fail(list, "must list 1 to " + std::to_string(kMaxJoints) + " actuators, got " +
                       std::to_string(list.node.size()));
  }
  std::vector<ActuatorConfig> actuators;
  std::vector<int> name_lines;
  for (std::size_t i = 0; i < list.node.size(); ++i) {
    const Field entry{list.node[i], indexPath(list.path, i)};
    ReadActuator a = readActuator(ctx, entry, defaults, period_s, safety);
    for (std::size_t j = 0; j < actuators.size(); ++j) {
      if (actuators[j].name == a.config.name) {
        ctx.fail(a.name, "duplicate actuator name '" + a.config.name + "' (first at line " +
                             std::to_string(name_lines[j]) + ")");
      }
    }
    name_lines.push_back(YamlContext::lineOf(a.name.node));
    actuators.push_back(std::move(a.config));
  }
  return actuators;
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::vector<std::string> readJoints(const YamlContext& ctx, const MapView& root,
                                    const std::vector<ActuatorConfig>& actuators) {
  std::vector<std::string> joints;
  const std::optional<Field> list = root.find("joints");
  if (!list) {  // no coupled joints: the kinematic joints are the actuators
    for (const ActuatorConfig& a : actuators) {
      joints.push_back(a.name);
    }
    return joints;
  }
  ctx.requireSequence(*list);
  if (list->node.size() < 1 || list->node.size() > kMaxJoints) {
    ctx.fail(*list, "must list 1 to " + std::to_string(kMaxJoints) + " joints, got " +
                        std::to_string(list->node.size()));
  }
  std::vector<int> lines;
  for (std::size_t i = 0; i < list->node.size(); ++i) {
    const Field entry{list->node[i], indexPath(list->path, i)};
    std::string name = ctx.identifier(entry);
    for (std::size_t j = 0; j < joints.size(); ++j) {
      if (joints[j] == name) {
        ctx.fail(entry, "duplicate joint name '" + name + "' (first at line " +
                            std::to_string(lines[j]) + ")");
      }
    }
    lines.push_back(YamlContext::lineOf(entry.node));
    joints.push_back(std::move(name));
  }
  for (const ActuatorConfig& a : actuators) {
    if (!contains(joints, a.name)) {
      ctx.fail(*list, "does not list actuator '" + a.name + "' (every actuator is a joint)");
    }
  }
  return joints;
}

std::vector<CouplingConfig> readCouplings(const YamlContext& ctx, const MapView& root,
                                          const std::vector<ActuatorConfig>& actuators,
                                          const std::vector<std::string>& joints) {
  std::vector<CouplingConfig> couplings;
  const std::optional<Field> list = root.find("couplings");
  if (!list) {
    return couplings;
  }
  ctx.requireSequence(*list);
  std::vector<std::string> actuator_names;
  actuator_names.reserve(actuators.size());
  for (const ActuatorConfig& a : actuators) {
    actuator_names.push_back(a.name);
  }
  for (std::size_t i = 0; i < list->node.size(); ++i) {
    const MapView view(ctx, Field{list->node[i], indexPath(list->path, i)}, kCouplingKeys);
    CouplingConfig c;
    const Field joint = view.require("joint");
    const Field actuator = view.require("actuator");
    c.joint = ctx.identifier(joint);
    c.actuator = ctx.identifier(actuator);
    c.ratio = ctx.nonZero(view.require("ratio"));
    if (const std::optional<Field> f = view.find("link_inertia_kg_m2")) {
      c.link_inertia_kg_m2 = ctx.nonNegative(*f);
    }
    if (!contains(actuator_names, c.actuator)) {
      ctx.fail(actuator, "no actuator named '" + c.actuator + "'");
    }
    if (!contains(joints, c.joint)) {
      ctx.fail(joint, "'" + c.joint + "' is not listed in joints");
    }
    if (contains(actuator_names, c.joint)) {
      ctx.fail(joint, "'" + c.joint + "' is an actuator; only a joint without one can be coupled");
    }
    for (std::size_t j = 0; j < couplings.size(); ++j) {
      if (couplings[j].joint == c.joint) {
        ctx.fail(joint, "'" + c.joint + "' is already coupled by " + indexPath(list->path, j));
      }
    }
    couplings.push_back(std::move(c));
  }
  return couplings;
}

void checkEveryJointIsDriven(const YamlContext& ctx, const MapView& root,
                             const RobotConfig& robot) {
  const std::optional<Field> list = root.find("joints");
  if (!list) {
    return;
  }
  for (std::size_t i = 0; i < robot.joints.size(); ++i) {
    const std::string& joint = robot.joints[i];
    bool driven = false;
    for (const ActuatorConfig& a : robot.actuators) {
      driven = driven || a.name == joint;
    }
    for (const CouplingConfig& c : robot.couplings) {
      driven = driven || c.joint == joint;
    }
    if (!driven) {
      ctx.fail(Field{list->node[i], indexPath(list->path, i)},
               "'" + joint + "' is neither an actuator nor the joint of a coupling");
    }
  }
}

// `homing_sequence: [[thumb_j1, thumb_j2], [index_abd, ...], ...]`: each
// group is homed together, the groups one after the other. Every name is an
// actuator that needs homing, listed once.
std::vector<std::vector<std::size_t>> readHomingSequence(
    const YamlContext& ctx, const MapView& root, const std::vector<ActuatorConfig>& actuators) {
  std::vector<std::vector<std::size_t>> groups;
  const std::optional<Field> list = root.find("homing_sequence");
  if (!list) {
    return groups;
  }
  ctx.requireSequence(*list);
  std::vector<std::string> seen;
  for (std::size_t g = 0; g < list->node.size(); ++g) {
    const Field group{list->node[g], indexPath(list->path, g)};
    ctx.requireSequence(group);
    if (group.node.size() == 0) {
      ctx.fail(group, "an empty group");
    }
    std::vector<std::size_t> members;
    for (std::size_t k = 0; k < group.node.size(); ++k) {
      const Field entry{group.node[k], indexPath(group.path, k)};
      const std::string name = ctx.identifier(entry);
      const auto it = std::find_if(actuators.begin(), actuators.end(),
                                   [&](const ActuatorConfig& a) { return a.name == name; });
      if (it == actuators.end()) {
        ctx.fail(entry, "no actuator named '" + name + "'");
      }
      if (it->homing.method == HomingMethod::kNone) {
        ctx.fail(entry, "'" + name + "' has no homing method (homing.method: none)");
      }
      if (contains(seen, name)) {
        ctx.fail(entry, "'" + name + "' is listed twice");
      }
      seen.push_back(name);
      members.push_back(static_cast<std::size_t>(it - actuators.begin()));
    }
    groups.push_back(std::move(members));
  }
  return groups;
}

std::vector<std::string_view> rootKeys() {
  std::vector<std::string_view> keys = keysOf(kRobotScalarFields);
  keys.insert(keys.end(), {"safety", "actuator_defaults", "actuators", "joints", "couplings",
                           "homing_sequence", "kinematics", "can", "daq", "physics"});
  return keys;
}

RobotConfig parse(const YamlContext& ctx, const YAML::Node& document) {
  const MapView root(ctx, Field{document, ""}, rootKeys());
  RobotConfig robot;
  robot.source_file = ctx.file();
  robot = readSection(ctx, kRobotScalarFields,
                      Layered(ctx, root, std::nullopt, root.line(), "", false), robot);
  const double period_s = static_cast<double>(robot.period_ns) * 1e-9;

  // The velocity filter runs at the loop rate: its cut-off must be below Nyquist.
  if (!(robot.velocity_filter_hz < 0.5 / period_s)) {
    ctx.fail(root.require("velocity_filter_hz"),
             "must be below half the loop rate (" + formatValue(0.5 / period_s) + " Hz)");
  }

  if (const std::optional<Field> f = root.find("safety")) {
    const MapView safety(ctx, *f, keysOf(kSafetyFields));
    robot.safety =
        readSection(ctx, kSafetyFields,
                    Layered(ctx, safety, std::nullopt, safety.line(), safety.path(), false));
    if (const std::optional<Field> t = safety.find("setpoint_timeout_s");
        t && !(robot.safety.setpoint_timeout_s > period_s)) {
      ctx.fail(*t, "must be longer than one period (" + formatValue(period_s) + " s)");
    }
  }

  const DefaultsMaps defaults = readDefaults(ctx, root);
  robot.actuators = readActuators(ctx, root, defaults, period_s, robot.safety);
  robot.joints = readJoints(ctx, root, robot.actuators);
  robot.couplings = readCouplings(ctx, root, robot.actuators, robot.joints);
  checkEveryJointIsDriven(ctx, root, robot);
  robot.homing_sequence = readHomingSequence(ctx, root, robot.actuators);
  // `kinematics:` is accepted as a key and left to the host kinematics code,
  // `can:` to drivers/can (can_config_loader.hpp), `daq:` (the Comedi board
  // layout) to drivers/daq (daq_config_loader.hpp), `physics:` (the MuJoCo
  // bench's balls and contacts) to host/physics (physics_config.hpp).
  return robot;
}

}  // namespace

RobotConfig loadRobotConfigFromString(std::string_view text, const std::string& name_for_messages) {
  const YamlContext ctx(name_for_messages);
  const YAML::Node document = detail::parseDocument(text, name_for_messages);
  try {
    return parse(ctx, document);
  } catch (const YAML::Exception& e) {  // not expected: every access is checked first
    throw ConfigError(name_for_messages, e.mark.is_null() ? 0 : e.mark.line + 1, "", e.msg);
  }
}

RobotConfig loadRobotConfig(const std::filesystem::path& path) {
  return loadRobotConfigFromString(detail::readConfigFile(path), path.string());
}

}  // namespace skillsynth::hal
