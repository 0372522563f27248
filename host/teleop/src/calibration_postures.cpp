#include "skillsynth/host/teleop/calibration_postures.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/yaml_line.hpp"

namespace skillsynth::host::teleop {
namespace {

/// All four fingers at one (abd, prox, mid) set, the thumb at its own.
CalibrationPosture hand(std::string name, std::string say, const double abd[4], double prox,
                        double mid, const double thumb[4]) {
  CalibrationPosture p;
  p.name = std::move(name);
  p.say = std::move(say);
  const char* const fingers[4] = {"index", "middle", "ring", "little"};
  for (int f = 0; f < 4; ++f) {
    const std::string n = fingers[f];
    p.joints_rad[n + "_abd"] = abd[f];
    p.joints_rad[n + "_prox"] = prox;
    p.joints_rad[n + "_mid"] = mid;
  }
  for (int j = 0; j < 4; ++j) {
    p.joints_rad["thumb_j" + std::to_string(j + 1)] = thumb[j];
  }
  return p;
}

}  // namespace

std::vector<CalibrationPosture> defaultCalibrationPostures() {
  // Inside config/gifu_hand.yaml's limits (flexion -0.17..1.57, abduction
  // +-0.35, positive towards the thumb); flexion moves the fingertips down
  // (-z) and back (-x), abduction sideways (y), so the 16 points are far
  // from coplanar.
  const double none[4] = {0.0, 0.0, 0.0, 0.0};
  const double spread[4] = {0.30, 0.10, -0.10, -0.30};
  const double thumb_flat[4] = {0.0, 0.0, 0.0, 0.0};
  const double thumb_out[4] = {0.4, 0.2, 0.1, 0.1};
  const double thumb_claw[4] = {0.8, 0.6, 0.4, 0.3};
  const double thumb_grasp[4] = {1.2, 0.9, 0.6, 0.4};
  return {
      hand("flat",
           "the hand flat: fingers straight and together, the thumb straight along the palm", none,
           0.0, 0.0, thumb_flat),
      hand("spread", "fingers spread wide and slightly bent, the thumb out to the side", spread,
           0.3, 0.2, thumb_out),
      hand("claw", "knuckles straight, the finger ends curled in (a claw), the thumb half bent",
           none, 0.2, 1.2, thumb_claw),
      hand("grasp", "fingers bent at the knuckles as if holding a tennis ball, the thumb opposed",
           none, 1.0, 0.6, thumb_grasp),
  };
}

std::vector<CalibrationPosture> readCalibrationPostures(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(locate(path, 0, "cannot read the file"));
  }
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parseCalibrationPostures(text, path);
}

std::vector<CalibrationPosture> parseCalibrationPostures(const std::string& text,
                                                         const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(locate(name, yamlLine(e.mark), e.msg));
  }
  if (!root.IsMap() || !root["postures"] || !root["postures"].IsSequence()) {
    throw InputError(
        locate(name, yamlLine(root), "expected 'postures:', a list of {name, say, joints}"));
  }
  std::vector<CalibrationPosture> out;
  std::set<std::string> seen;
  for (const YAML::Node& p : root["postures"]) {
    const std::size_t line = yamlLine(p);
    if (!p.IsMap()) {
      throw InputError(locate(name, line, "a posture must be a mapping {name, say, joints}"));
    }
    for (const auto& kv : p) {
      const auto key = kv.first.as<std::string>();
      if (key != "name" && key != "say" && key != "joints") {
        throw InputError(locate(name, yamlLine(kv.first),
                                "unknown key '" + key + "' (expected name, say, joints)"));
      }
    }
    CalibrationPosture c;
    c.line = line;
    if (!p["name"] || !p["name"].IsScalar() || p["name"].as<std::string>().empty()) {
      throw InputError(locate(name, line, "posture without a 'name'"));
    }
    c.name = p["name"].as<std::string>();
    if (!seen.insert(c.name).second) {
      throw InputError(locate(name, line, "posture '" + c.name + "' given twice"));
    }
    c.say = p["say"] ? p["say"].as<std::string>() : "shape your hand like the robot's";
    const YAML::Node joints = p["joints"];
    if (!joints || !joints.IsMap() || joints.size() == 0) {
      throw InputError(locate(
          name, line, "posture '" + c.name + "': 'joints' must map joint names to angles (rad)"));
    }
    for (const auto& kv : joints) {
      const auto joint = kv.first.as<std::string>();
      double v = 0.0;
      try {
        v = kv.second.as<double>();
      } catch (const YAML::Exception&) {
        throw InputError(locate(name, yamlLine(kv.second),
                                "posture '" + c.name + "': joints." + joint + " is not a number"));
      }
      if (!std::isfinite(v)) {
        throw InputError(locate(name, yamlLine(kv.second),
                                "posture '" + c.name + "': joints." + joint + " is not finite"));
      }
      c.joints_rad[joint] = v;
    }
    out.push_back(std::move(c));
  }
  if (out.empty()) {
    throw InputError(locate(name, yamlLine(root["postures"]), "no postures"));
  }
  return out;
}

std::vector<double> postureVector(const CalibrationPosture& posture,
                                  const std::vector<std::string>& names,
                                  const std::vector<JointLimit>& limits,
                                  const std::string& source) {
  const std::string where = locate(source, posture.line, "posture '" + posture.name + "'");
  for (const auto& [joint, v] : posture.joints_rad) {
    if (std::find(names.begin(), names.end(), joint) == names.end()) {
      throw InputError((where + ": no joint '").append(joint).append("' on this robot"));
    }
  }
  std::vector<double> q(names.size(), 0.0);
  for (std::size_t j = 0; j < names.size(); ++j) {
    const auto it = posture.joints_rad.find(names[j]);
    q[j] = it == posture.joints_rad.end() ? 0.0 : it->second;
    if (q[j] < limits[j].min_rad || q[j] > limits[j].max_rad) {
      std::ostringstream msg;
      msg << where << ": " << names[j] << " = " << q[j] << " rad is outside its limits ["
          << limits[j].min_rad << ", " << limits[j].max_rad << "]";
      throw InputError(msg.str());
    }
  }
  return q;
}

FingertipKinematics::FingertipKinematics(const kinematics::RobotKinematics& robot,
                                         const std::vector<std::string>& fingers,
                                         const std::vector<std::string>& joint_names) {
  for (const std::string& f : fingers) {
    // Forward only: the IK tables (0.2 s and 12 MB a finger) would go unused.
    parts_.push_back(
        std::make_unique<kinematics::RobotIk>(robot, f, kinematics::RobotIk::Use::kForwardOnly));
    std::vector<std::size_t> idx;
    for (const std::string& j : parts_.back()->jointNames()) {
      const auto it = std::find(joint_names.begin(), joint_names.end(), j);
      if (it == joint_names.end()) {
        throw InputError(("finger " + f)
                             .append(" has joint '")
                             .append(j)
                             .append("', which the controller does not have"));
      }
      idx.push_back(static_cast<std::size_t>(it - joint_names.begin()));
    }
    joints_.push_back(std::move(idx));
  }
}

FingertipKinematics::~FingertipKinematics() = default;

std::vector<Eigen::Vector3d> FingertipKinematics::tipsMm(const std::vector<double>& q_rad) const {
  std::vector<Eigen::Vector3d> out;
  for (std::size_t p = 0; p < parts_.size(); ++p) {
    Eigen::VectorXd q(parts_[p]->dof());
    for (std::size_t k = 0; k < joints_[p].size(); ++k) {
      q[static_cast<Eigen::Index>(k)] = q_rad.at(joints_[p][k]);
    }
    out.emplace_back(parts_[p]->forward(q).translation() * 1e3);
  }
  return out;
}

}  // namespace skillsynth::host::teleop
