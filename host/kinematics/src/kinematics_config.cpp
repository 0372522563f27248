#include "skillsynth/host/kinematics/kinematics_config.hpp"

#include <yaml-cpp/yaml.h>

#include <stdexcept>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/kinematics/ur_ik.hpp"
#include "skillsynth/host/yaml_line.hpp"

namespace skillsynth::host::kinematics {
namespace {

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& what) const {
    const auto line = yamlLine(node);
    throw InputError(locate(file_, line, what));
  }

  YAML::Node child(const YAML::Node& parent, const std::string& key) const {
    YAML::Node node = parent[key];
    if (!node) {
      fail(parent, "missing key '" + key + "'");
    }
    return node;
  }

  double number(const YAML::Node& node, const std::string& what) const {
    try {
      return node.as<double>();
    } catch (const YAML::Exception&) {
      fail(node, what + ": expected a number");
    }
  }

  double number(const YAML::Node& parent, const std::string& key, double fallback) const {
    const YAML::Node node = parent[key];
    return node ? number(node, key) : fallback;
  }

  std::string text(const YAML::Node& parent, const std::string& key,
                   const std::string& fallback) const {
    const YAML::Node node = parent[key];
    if (!node) {
      return fallback;
    }
    if (!node.IsScalar()) {
      fail(node, key + ": expected text");
    }
    return node.as<std::string>();
  }

  Eigen::Vector3d vector3(const YAML::Node& parent, const std::string& key) const {
    const YAML::Node node = parent[key];
    if (!node) {
      return Eigen::Vector3d::Zero();
    }
    if (!node.IsSequence() || node.size() != 3) {
      fail(node, key + ": expected [x, y, z]");
    }
    return {number(node[0], key), number(node[1], key), number(node[2], key)};
  }

  std::pair<double, double> range(const YAML::Node& parent, const std::string& key) const {
    const YAML::Node node = child(parent, key);
    if (!node.IsSequence() || node.size() != 2) {
      fail(node, key + ": expected [min, max]");
    }
    const double lo = number(node[0], key);
    const double hi = number(node[1], key);
    if (!(lo < hi)) {
      fail(node, key + ": min must be below max");
    }
    return {lo, hi};
  }

  Pose transform(const YAML::Node& parent, const std::string& key) const {
    const YAML::Node node = parent[key];
    if (!node) {
      return Pose::Identity();
    }
    return poseFromRpy(vector3(node, "xyz_m"), vector3(node, "rpy_rad"));
  }

  DhChain chain(const YAML::Node& parent) const {
    const YAML::Node list = child(parent, "joints");
    if (!list.IsSequence() || list.size() == 0 ||
        list.size() > static_cast<std::size_t>(kMaxChainDof)) {
      fail(list, "joints: expected a list of 1 to " + std::to_string(kMaxChainDof) + " DH joints");
    }
    std::vector<DhJoint> joints;
    for (const YAML::Node& entry : list) {
      DhJoint j;
      j.name = text(entry, "name", "");
      if (j.name.empty()) {
        fail(entry, "joint without a name");
      }
      j.d_m = number(entry, "d_m", 0.0);
      j.a_m = number(entry, "a_m", 0.0);
      j.alpha_rad = number(entry, "alpha_rad", 0.0);
      j.theta_offset_rad = number(entry, "theta_offset_rad", 0.0);
      const auto [lo, hi] = range(entry, "range_rad");
      j.min_rad = lo;
      j.max_rad = hi;
      joints.push_back(j);
    }
    return DhChain(joints, transform(parent, "base"), transform(parent, "tool"));
  }

 private:
  std::string file_;
};

}  // namespace

std::vector<std::string> fingerActuatorNames(const std::string& finger) {
  return {finger + "_abd", finger + "_prox", finger + "_mid"};
}

RobotKinematics loadRobotKinematics(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(locate(path, 0, "cannot read the file"));
  } catch (const YAML::Exception& e) {
    throw InputError(locate(path, yamlLine(e.mark), e.msg));
  }
  const Reader reader(path);
  RobotKinematics robot;
  robot.source_file = path;
  robot.name = reader.text(root, "name", path);
  const YAML::Node kin = root["kinematics"];
  if (!kin) {
    throw InputError(locate(path, 0, "no 'kinematics:' section"));
  }
  robot.source = reader.text(kin, "source", "");
  const std::string model = reader.text(kin, "model", "");
  try {
    if (model == "ur" || model == "chain") {
      robot.model = model == "ur" ? KinematicsModel::kUr : KinematicsModel::kChain;
      robot.chain = reader.chain(kin);
      if (robot.model == KinematicsModel::kUr) {
        (void)UrKinematics(robot.chain);  // throws if the DH table lacks the UR structure
      }
    } else if (model == "gifu_hand") {
      robot.model = KinematicsModel::kGifuHand;
      GifuHandKinematics& hand = robot.hand;
      const YAML::Node finger = reader.child(kin, "finger");
      const YAML::Node links = reader.child(finger, "links_m");
      if (!links.IsSequence() || links.size() != 3) {
        reader.fail(links, "links_m: expected [proximal, middle, distal]");
      }
      for (std::size_t i = 0; i < 3; ++i) {
        hand.finger.link_m[i] = reader.number(links[i], "links_m");
        if (!(hand.finger.link_m[i] > 0.0)) {
          reader.fail(links[i], "links_m: lengths must be positive");
        }
      }
      hand.finger.coupling_ratio = reader.number(finger, "coupling_ratio", 1.0);
      const char* const ranges[3] = {"abd_range_rad", "prox_range_rad", "mid_range_rad"};
      for (int i = 0; i < 3; ++i) {
        const auto [lo, hi] = reader.range(finger, ranges[i]);
        hand.finger.lower_rad[i] = lo;
        hand.finger.upper_rad[i] = hi;
      }
      if (const YAML::Node table = finger["table"]) {
        hand.table.abduction_bins = static_cast<int>(reader.number(table, "abduction_bins", 70));
        hand.table.flexion_bins = static_cast<int>(reader.number(table, "flexion_bins", 90));
        if (hand.table.abduction_bins < 2 || hand.table.flexion_bins < 2) {
          reader.fail(table, "table: at least 2 bins per joint");
        }
      }
      const YAML::Node fingers = reader.child(kin, "fingers");
      if (!fingers.IsSequence() || fingers.size() == 0) {
        reader.fail(fingers, "fingers: expected a list of {name, base}");
      }
      for (const YAML::Node& entry : fingers) {
        FingerPlacement placement;
        placement.name = reader.text(entry, "name", "");
        if (placement.name.empty()) {
          reader.fail(entry, "finger without a name");
        }
        placement.T_hand_finger = reader.transform(entry, "base");
        hand.fingers.push_back(placement);
      }
      hand.thumb = reader.chain(reader.child(kin, "thumb"));
    } else {
      reader.fail(kin, "model: expected ur, chain or gifu_hand, got '" + model + "'");
    }
  } catch (const std::invalid_argument& e) {
    throw InputError(locate(path, yamlLine(kin), e.what()));
  }
  return robot;
}

}  // namespace skillsynth::host::kinematics
