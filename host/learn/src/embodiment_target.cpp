#include "skillsynth/host/learn/embodiment_target.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/kinematics/chain_ik.hpp"
#include "skillsynth/host/kinematics/ur_ik.hpp"
#include "skillsynth/host/yaml_line.hpp"

namespace skillsynth::host::learn {

namespace {

/// Per joint, the velocity limit of the HAL actuator of the same name
/// (`limits.velocity_max_rad_s`); empty when the file has no HAL part (a
/// YAML with only a kinematics section is a valid target without them) or
/// it lacks one of the joints.
Eigen::VectorXd velocityLimitsOf(const std::string& path,
                                 const std::vector<std::string>& joint_names) {
  std::optional<hal::RobotConfig> hal_config;
  try {
    hal_config = hal::loadRobotConfig(path);
  } catch (const std::exception&) {
    hal_config.reset();
  }
  if (!hal_config) {
    return {};
  }
  Eigen::VectorXd v(static_cast<Eigen::Index>(joint_names.size()));
  bool all = true;
  for (std::size_t i = 0; i < joint_names.size(); ++i) {
    bool found = false;
    for (const auto& a : hal_config->actuators) {
      if (a.name == joint_names[i]) {
        v[static_cast<Eigen::Index>(i)] = a.limits.velocity_max_rad_s;
        found = true;
      }
    }
    all = all && found;
  }
  return all ? v : Eigen::VectorXd();
}

/// `kinematics: acceleration_max_rad_s2`, one per joint; empty when absent.
Eigen::VectorXd accelerationLimitsOf(const std::string& path, const YAML::Node& kinematics,
                                     int dof) {
  const YAML::Node acc = kinematics["acceleration_max_rad_s2"];
  if (!acc) {
    return {};
  }
  if (!acc.IsSequence() || static_cast<int>(acc.size()) != dof) {
    throw InputError(
        locate(path, yamlLine(acc), "acceleration_max_rad_s2: expected one value per joint"));
  }
  Eigen::VectorXd limits(dof);
  for (int i = 0; i < dof; ++i) {
    try {
      limits[i] = acc[static_cast<std::size_t>(i)].as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(locate(path, yamlLine(acc), "acceleration_max_rad_s2: expected numbers"));
    }
  }
  return limits;
}

/// The embodiment section's `field`: a list of `count` numbers.
Eigen::VectorXd embodimentNumbers(const std::string& path, const YAML::Node& n, const char* field,
                                  int count) {
  const auto line = yamlLine(n);
  if (!n.IsSequence() || static_cast<int>(n.size()) != count) {
    throw InputError(locate(
        path, line,
        std::string("embodiment: ") + field + ": expected " + std::to_string(count) + " numbers"));
  }
  Eigen::VectorXd v(count);
  for (int i = 0; i < count; ++i) {
    try {
      v[i] = n[static_cast<std::size_t>(i)].as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(
          locate(path, line, std::string("embodiment: ") + field + ": expected numbers"));
    }
  }
  return v;
}

/// `kinematics: embodiment:`: seed_rad (within each joint's range) and
/// tool_rotvec_rad, any other field refused.
void readEmbodimentSection(const std::string& path, const YAML::Node& emb,
                           EmbodimentTarget& target) {
  const auto& chain = target.kinematics.chain;
  if (!emb.IsMap()) {
    throw InputError(
        locate(path, yamlLine(emb), "embodiment: expected a map (seed_rad, tool_rotvec_rad)"));
  }
  for (const auto& kv : emb) {
    const auto key = kv.first.as<std::string>();
    if (key != "seed_rad" && key != "tool_rotvec_rad") {
      throw InputError(
          locate(path, yamlLine(kv.first),
                 "embodiment: unknown field '" + key + "' (seed_rad, tool_rotvec_rad)"));
    }
  }
  if (const YAML::Node seed = emb["seed_rad"]) {
    target.seed_rad = embodimentNumbers(path, seed, "seed_rad", chain.dof());
    for (int i = 0; i < chain.dof(); ++i) {
      if (target.seed_rad[i] < chain.lower()[i] || target.seed_rad[i] > chain.upper()[i]) {
        throw InputError(
            locate(path, yamlLine(seed),
                   "embodiment: seed_rad: " + target.joint_names[static_cast<std::size_t>(i)] +
                       " outside its range"));
      }
    }
  }
  if (const YAML::Node tool = emb["tool_rotvec_rad"]) {
    target.tool_rotvec_rad = embodimentNumbers(path, tool, "tool_rotvec_rad", 3);
    target.tool_rotvec_given = true;
  }
}

}  // namespace

EmbodimentTarget loadEmbodimentTarget(const std::string& path) {
  EmbodimentTarget target;
  target.kinematics = kinematics::loadRobotKinematics(path);
  if (target.kinematics.model == kinematics::KinematicsModel::kGifuHand) {
    throw InputError(
        locate(path, 0, "kinematics: a hand is not an embodiment target (arm chains only)"));
  }
  const auto& chain = target.kinematics.chain;
  for (const auto& j : chain.joints()) {
    target.joint_names.push_back(j.name);
    target.reach_m += std::abs(j.a_m) + std::abs(j.d_m);
  }
  target.reach_m += chain.tool().translation().norm();
  target.capsules = loadCapsuleModel(path, chain.dof());
  target.velocity_max_rad_s = velocityLimitsOf(path, target.joint_names);
  const YAML::Node root = YAML::LoadFile(path);
  target.acceleration_max_rad_s2 = accelerationLimitsOf(path, root["kinematics"], chain.dof());
  if (const YAML::Node emb = root["kinematics"]["embodiment"]) {
    readEmbodimentSection(path, emb, target);
  }
  return target;
}

struct TrajectoryIk::Impl {
  const EmbodimentTarget* target = nullptr;
  std::optional<kinematics::UrKinematics> ur;
  std::optional<kinematics::ChainIkSolver> chain_ik;
  std::optional<kinematics::ChainIkSolver> first_ik;  ///< more restarts, for the first pose
};

TrajectoryIk::TrajectoryIk(const EmbodimentTarget& target, int max_restarts,
                           int first_pose_restarts)
    : impl_(std::make_unique<Impl>()) {
  impl_->target = &target;
  if (target.kinematics.model == kinematics::KinematicsModel::kUr) {
    impl_->ur.emplace(target.kinematics.chain);
  } else {
    kinematics::ChainIkOptions o;
    o.max_restarts = max_restarts;
    o.max_iterations = 60;
    o.position_tolerance_m = 1e-4;  // 0.1 mm: far below the demonstration's noise
    o.orientation_tolerance_rad = 1e-3;
    impl_->chain_ik.emplace(target.kinematics.chain, o);
    o.max_restarts = std::max(max_restarts, first_pose_restarts);
    impl_->first_ik.emplace(target.kinematics.chain, o);
  }
}

TrajectoryIk::~TrajectoryIk() = default;

Eigen::VectorXd TrajectoryIk::defaultSeed() const {
  const auto& chain = impl_->target->kinematics.chain;
  if (impl_->target->seed_rad.size() == chain.dof()) {
    return impl_->target->seed_rad;
  }
  Eigen::VectorXd seed(chain.dof());
  if (impl_->ur) {
    // Elbow up, wrist pointing down: the usual UR working posture.
    seed << 0.0, -1.5707963267948966, 1.5707963267948966, -1.5707963267948966, -1.5707963267948966,
        0.0;
    return seed;
  }
  for (int i = 0; i < chain.dof(); ++i) {
    const double lo = chain.lower()[i];
    const double hi = chain.upper()[i];
    // A slightly bent arm avoids the stretched singularity of q = 0.
    seed[i] =
        (lo <= 0.0 && hi >= 0.0) ? (i % 2 == 1 ? std::clamp(0.5, lo, hi) : 0.0) : 0.5 * (lo + hi);
  }
  return seed;
}

bool TrajectoryIk::solve(const kinematics::Pose& target, const Eigen::VectorXd& seed,
                         Eigen::VectorXd& q) const {
  if (impl_->ur) {
    const kinematics::UrJoints s = seed;
    if (const auto sol = impl_->ur->solveNearest(target, s)) {
      q = *sol;
      return true;
    }
    q = seed;
    return false;
  }
  const kinematics::JointVector s = seed;
  const auto r = impl_->chain_ik->solve(target, s);
  q = r.q;
  return r.success;
}

bool TrajectoryIk::solveFirst(const kinematics::Pose& target, Eigen::VectorXd& q) const {
  const Eigen::VectorXd seed = defaultSeed();
  if (impl_->ur) {
    return solve(target, seed, q);  // the closed form has every branch already
  }
  const kinematics::JointVector s = seed;
  const auto r = impl_->first_ik->solve(target, s);
  q = r.q;
  return r.success;
}

}  // namespace skillsynth::host::learn
