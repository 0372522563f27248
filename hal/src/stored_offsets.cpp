#include "skillsynth/hal/stored_offsets.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <string_view>

#include "skillsynth/hal/config_error.hpp"
#include "yaml_fields.hpp"

namespace skillsynth::hal {

using detail::Field;
using detail::MapView;
using detail::YamlContext;

StoredOffsets loadStoredOffsetsFromString(const std::string& text,
                                          const std::string& name_for_messages,
                                          const RobotConfig& config) {
  const YamlContext ctx(name_for_messages);
  const YAML::Node document = detail::parseDocument(text, name_for_messages);
  const MapView root(ctx, Field{document, ""}, {"robot", "offsets_rad"});
  const Field robot = root.require("robot");
  if (const std::string id = ctx.identifier(robot); id != config.name) {
    ctx.fail(robot, "the offsets of robot '" + id + "', not of '" + config.name + "'");
  }
  std::vector<std::string_view> names;
  names.reserve(config.actuators.size());
  for (const ActuatorConfig& a : config.actuators) {
    names.emplace_back(a.name);
  }
  StoredOffsets out(config.actuators.size());
  const MapView offsets(ctx, root.require("offsets_rad"), names);
  for (std::size_t i = 0; i < config.actuators.size(); ++i) {
    if (const std::optional<Field> f = offsets.find(config.actuators[i].name)) {
      out[i] = ctx.number(*f);
    }
  }
  return out;
}

StoredOffsets loadStoredOffsets(const std::filesystem::path& path, const RobotConfig& config) {
  return loadStoredOffsetsFromString(detail::readConfigFile(path), path.string(), config);
}

std::string formatStoredOffsets(const std::string& robot, const std::vector<std::string>& names,
                                const StoredOffsets& offsets_rad) {
  std::string out =
      "# written by skillsynth home --save: what referencing adds to each\n"
      "# decoded angle, rad (docs/safety.md, Homing)\nrobot: " +
      robot + "\noffsets_rad:";
  char value[64];
  bool any = false;
  for (std::size_t i = 0; i < names.size() && i < offsets_rad.size(); ++i) {
    if (offsets_rad[i]) {
      std::snprintf(value, sizeof value, "%.17g", *offsets_rad[i]);
      out += "\n  " + names[i] + ": " + value;
      any = true;
    }
  }
  return out + (any ? "\n" : " {}\n");
}

}  // namespace skillsynth::hal
