#include "skillsynth/host/physics/physics_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <functional>
#include <map>
#include <stdexcept>

#include "skillsynth/host/input_error.hpp"

namespace skillsynth::host::physics {
namespace {

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& field,
                         const std::string& what) const {
    const auto line = node.IsDefined() ? static_cast<std::size_t>(node.Mark().line + 1) : 0U;
    throw InputError(locate(file_, line, field + ": " + what));
  }

  double number(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) {
      fail(node, field, "expected a number");
    }
    try {
      return node.as<double>();
    } catch (const YAML::Exception&) {
      fail(node, field, "expected a number");
    }
  }

  double positive(const YAML::Node& node, const std::string& field) const {
    const double v = number(node, field);
    if (!(v > 0.0)) {
      fail(node, field, "must be > 0");
    }
    return v;
  }

  std::string text(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) {
      fail(node, field, "expected text");
    }
    return node.as<std::string>();
  }

  /// Calls the handler of every key of the map `node`; a key without a
  /// handler is an error.
  void forEachKey(
      const YAML::Node& node, const std::string& path,
      const std::map<std::string, std::function<void(const YAML::Node&, const std::string&)>>&
          handlers) const {
    if (!node.IsMap()) {
      fail(node, path, "expected a map");
    }
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      std::string field = path;
      if (!field.empty()) {
        field += ".";
      }
      field += key;
      const auto it = handlers.find(key);
      if (it == handlers.end()) {
        fail(kv.first, field, "unknown key");
      }
      it->second(kv.second, field);
    }
  }

 private:
  std::string file_;
};

}  // namespace

const BallKind& PhysicsConfig::ballKind(const std::string& name) const {
  const auto it =
      std::find_if(balls.begin(), balls.end(), [&](const BallKind& b) { return b.name == name; });
  if (it == balls.end()) {
    std::string known;
    for (const BallKind& b : balls) {
      known += (known.empty() ? "" : ", ") + b.name;
    }
    throw std::out_of_range("no ball kind '" + name + "' (the config has: " + known + ")");
  }
  return *it;
}

PhysicsConfig loadPhysicsConfig(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(locate(path, 0, "cannot read the file"));
  } catch (const YAML::Exception& e) {
    throw InputError(locate(path, static_cast<std::size_t>(e.mark.line) + 1, e.msg));
  }
  const Reader r(path);
  const YAML::Node section = root["physics"];
  if (!section) {
    throw InputError(locate(path, 0, "no 'physics:' section"));
  }
  PhysicsConfig c;
  c.source_file = path;
  YAML::Node pair_node;
  std::vector<bool> own_friction;
  using Node = const YAML::Node&;
  using Field = const std::string&;
  r.forEachKey(
      section, "physics",
      {{"timestep_s", [&](Node n, Field f) { c.timestep_s = r.positive(n, f); }},
       {"hand_tilt_rad", [&](Node n, Field f) { c.hand_tilt_rad = r.number(n, f); }},
       {"rest_flexion_rad", [&](Node n, Field f) { c.rest_flexion_rad = r.number(n, f); }},
       {"finger_radius_m", [&](Node n, Field f) { c.finger_radius_m = r.positive(n, f); }},
       {"palm",
        [&](Node n, Field f) {
          r.forEachKey(n, f,
                       {{"length_m", [&](Node m, Field g) { c.palm_length_m = r.positive(m, g); }},
                        {"width_m", [&](Node m, Field g) { c.palm_width_m = r.positive(m, g); }},
                        {"centre_m", [&](Node m, Field g) {
                           if (!m.IsSequence() || m.size() != 2) {
                             r.fail(m, g, "expected [x, y]");
                           }
                           c.palm_centre_m = {r.number(m[0], g), r.number(m[1], g)};
                         }}});
        }},
       {"armature_kg_m2",
        [&](Node n, Field f) {
          ArmatureConfig& a = c.armature;
          r.forEachKey(
              n, f,
              {{"abduction", [&](Node m, Field g) { a.abduction_kg_m2 = r.positive(m, g); }},
               {"proximal", [&](Node m, Field g) { a.proximal_kg_m2 = r.positive(m, g); }},
               {"middle", [&](Node m, Field g) { a.middle_kg_m2 = r.positive(m, g); }},
               {"distal", [&](Node m, Field g) { a.distal_kg_m2 = r.positive(m, g); }},
               {"thumb", [&](Node m, Field g) { a.thumb_kg_m2 = r.positive(m, g); }}});
        }},
       {"solref_timeconst_s", [&](Node n, Field f) { c.solref_timeconst_s = r.positive(n, f); }},
       {"hand_friction", [&](Node n, Field f) { c.hand_friction = r.positive(n, f); }},
       {"ball_friction", [&](Node n, Field f) { c.ball_friction = r.positive(n, f); }},
       {"balls",
        [&](Node n, Field f) {
          if (!n.IsSequence() || n.size() == 0) {
            r.fail(n, f, "expected a list of {name, radius_m, mass_kg[, friction]}");
          }
          for (std::size_t i = 0; i < n.size(); ++i) {
            BallKind b;
            bool has_friction = false;
            const std::string g = f + "[" + std::to_string(i) + "]";
            r.forEachKey(n[i], g,
                         {{"name", [&](Node m, Field h) { b.name = r.text(m, h); }},
                          {"radius_m", [&](Node m, Field h) { b.radius_m = r.positive(m, h); }},
                          {"mass_kg", [&](Node m, Field h) { b.mass_kg = r.positive(m, h); }},
                          {"friction", [&](Node m, Field h) {
                             b.friction = r.positive(m, h);
                             has_friction = true;
                           }}});
            if (b.name.empty()) {
              r.fail(n[i], g + ".name", "missing");
            }
            c.balls.push_back(b);
            own_friction.push_back(has_friction);
          }
        }},
       {"ball_pair",
        [&](Node n, Field f) {
          c.ball_pair = r.text(n, f);
          pair_node = n;
        }},
       {"ball_start_m", [&](Node n, Field f) {
          if (!n.IsSequence() || n.size() != 2) {
            r.fail(n, f, "expected [[x, y, z], [x, y, z]]");
          }
          for (std::size_t k = 0; k < 2; ++k) {
            if (!n[k].IsSequence() || n[k].size() != 3) {
              r.fail(n[k], f, "expected [x, y, z]");
            }
            for (std::size_t a = 0; a < 3; ++a) {
              c.ball_start_m[k][a] = r.number(n[k][a], f);
            }
          }
        }}});
  if (c.balls.empty()) {
    r.fail(section, "physics.balls", "missing");
  }
  for (std::size_t i = 0; i < c.balls.size(); ++i) {
    if (!own_friction[i]) {
      c.balls[i].friction = c.ball_friction;
    }
  }
  if (c.ball_pair.empty()) {
    c.ball_pair = c.balls.front().name;
  } else {
    try {
      (void)c.ballKind(c.ball_pair);
    } catch (const std::out_of_range& e) {
      r.fail(pair_node, "physics.ball_pair", e.what());
    }
  }
  return c;
}

}  // namespace skillsynth::host::physics
