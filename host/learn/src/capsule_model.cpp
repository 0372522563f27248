#include "skillsynth/host/learn/capsule_model.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/yaml_line.hpp"

namespace skillsynth::host::learn {
namespace {

[[noreturn]] void fail(const std::string& path, const YAML::Node& node, const std::string& what) {
  const auto line = yamlLine(node);
  throw InputError(locate(path, line, "collision: " + what));
}

double number(const std::string& path, const YAML::Node& node, const std::string& what) {
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    fail(path, node, what + ": expected a number");
  }
}

Eigen::Vector3d point(const std::string& path, const YAML::Node& entry, const char* key) {
  const YAML::Node node = entry[key];
  if (!node || !node.IsSequence() || node.size() != 3) {
    fail(path, node ? node : entry, std::string(key) + ": expected [x, y, z] in metres");
  }
  return {number(path, node[0], key), number(path, node[1], key), number(path, node[2], key)};
}

}  // namespace

CapsuleModel loadCapsuleModel(const std::string& path, int dof) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(locate(path, 0, "cannot read the file"));
  } catch (const YAML::Exception& e) {
    throw InputError(locate(path, yamlLine(e.mark), e.msg));
  }
  CapsuleModel model;
  const YAML::Node collision = root["kinematics"] ? root["kinematics"]["collision"] : YAML::Node();
  if (!collision) {
    return model;
  }
  for (const auto& kv : collision) {
    const auto key = kv.first.as<std::string>();
    if (key != "source" && key != "min_frame_gap" && key != "capsules") {
      fail(path, kv.first, "unknown key '" + key + "'");
    }
  }
  if (collision["source"]) {
    model.source = collision["source"].as<std::string>();
  }
  if (collision["min_frame_gap"]) {
    model.min_frame_gap =
        static_cast<int>(number(path, collision["min_frame_gap"], "min_frame_gap"));
    if (model.min_frame_gap < 1) {
      fail(path, collision["min_frame_gap"], "min_frame_gap: must be at least 1");
    }
  }
  const YAML::Node capsules = collision["capsules"];
  if (!capsules || !capsules.IsSequence()) {
    fail(path, capsules ? capsules : collision, "capsules: expected a list");
  }
  for (const YAML::Node& entry : capsules) {
    for (const auto& kv : entry) {
      const auto key = kv.first.as<std::string>();
      if (key != "name" && key != "frame" && key != "from_m" && key != "to_m" &&
          key != "radius_m") {
        fail(path, kv.first, "unknown key '" + key + "'");
      }
    }
    Capsule c;
    c.name = entry["name"] ? entry["name"].as<std::string>() : "";
    if (!entry["frame"]) {
      fail(path, entry, "capsule '" + c.name + "': missing frame");
    }
    const double frame = number(path, entry["frame"], "frame");
    if (frame < 0 || frame > dof || frame != static_cast<int>(frame)) {
      fail(path, entry["frame"], "frame: expected an integer in 0.." + std::to_string(dof));
    }
    c.frame = static_cast<int>(frame);
    c.from_m = point(path, entry, "from_m");
    c.to_m = point(path, entry, "to_m");
    if (!entry["radius_m"]) {
      fail(path, entry, "capsule '" + c.name + "': missing radius_m");
    }
    c.radius_m = number(path, entry["radius_m"], "radius_m");
    if (!(c.radius_m > 0.0)) {
      fail(path, entry["radius_m"], "radius_m: must be positive");
    }
    model.capsules.push_back(c);
  }
  return model;
}

std::vector<kinematics::Pose> chainFrames(const kinematics::DhChain& chain,
                                          const kinematics::JointVector& q) {
  std::vector<kinematics::Pose> frames;
  frames.reserve(static_cast<std::size_t>(chain.dof()) + 1);
  frames.push_back(chain.base());
  for (int i = 0; i < chain.dof(); ++i) {
    frames.push_back(frames.back() * kinematics::DhChain::linkTransform(
                                         chain.joints()[static_cast<std::size_t>(i)], q[i]));
  }
  return frames;
}

double segmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                       const Eigen::Vector3d& q0, const Eigen::Vector3d& q1) {
  // Closest points of two segments (Ericson, Real-Time Collision Detection, 5.1.9).
  const Eigen::Vector3d d1 = p1 - p0;
  const Eigen::Vector3d d2 = q1 - q0;
  const Eigen::Vector3d r = p0 - q0;
  const double a = d1.squaredNorm();
  const double e = d2.squaredNorm();
  const double f = d2.dot(r);
  constexpr double kEps = 1e-18;
  double s = 0.0;
  double t = 0.0;
  if (a <= kEps && e <= kEps) {
    return r.norm();
  }
  if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > kEps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p0 + s * d1) - (q0 + t * d2)).norm();
}

CollisionCheck checkSelfCollision(const CapsuleModel& model, const kinematics::DhChain& chain,
                                  const kinematics::JointVector& q) {
  CollisionCheck check;
  check.clearance_m = std::numeric_limits<double>::infinity();
  if (model.empty()) {
    return check;
  }
  const auto frames = chainFrames(chain, q);
  const std::size_t n = model.capsules.size();
  std::vector<Eigen::Vector3d> from(n);
  std::vector<Eigen::Vector3d> to(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& c = model.capsules[i];
    from[i] = frames[static_cast<std::size_t>(c.frame)] * c.from_m;
    to[i] = frames[static_cast<std::size_t>(c.frame)] * c.to_m;
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const auto& a = model.capsules[i];
      const auto& b = model.capsules[j];
      if (std::abs(a.frame - b.frame) < model.min_frame_gap) {
        continue;
      }
      const double clearance =
          segmentDistance(from[i], to[i], from[j], to[j]) - a.radius_m - b.radius_m;
      check.clearance_m = std::min(check.clearance_m, clearance);
      if (clearance < 0.0 && !check.colliding) {
        check.colliding = true;
        check.first = static_cast<int>(i);
        check.second = static_cast<int>(j);
      }
    }
  }
  return check;
}

}  // namespace skillsynth::host::learn
