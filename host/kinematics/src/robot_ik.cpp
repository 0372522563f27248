#include "skillsynth/host/kinematics/robot_ik.hpp"

#include <optional>
#include <stdexcept>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/kinematics/ur_ik.hpp"

namespace skillsynth::host::kinematics {
namespace {

constexpr double kPositionToleranceM = 1e-6;
constexpr double kOrientationToleranceRad = 1e-6;

JointVector toJoint(const Eigen::VectorXd& v) {
  return JointVector(v);
}

}  // namespace

struct RobotIk::Impl {
  const RobotKinematics* robot = nullptr;
  const DhChain* chain = nullptr;  // arm or thumb
  std::optional<UrKinematics> ur;
  std::unique_ptr<ChainIkSolver> pose_solver;
  std::unique_ptr<ChainIkSolver> position_solver;
  std::unique_ptr<ChainIkSolver> local_pose_solver;      // no restarts
  std::unique_ptr<ChainIkSolver> local_position_solver;  // no restarts
  const FingerGeometry* finger = nullptr;                // finger
  std::unique_ptr<FingerIkTable> table;                  // finger, unless Use::kForwardOnly
  Pose T_hand_finger = Pose::Identity();
  Pose T_finger_hand = Pose::Identity();
  bool position_only_part = false;  // finger or thumb
};

RobotIk::RobotIk(const RobotKinematics& robot, const std::string& part, Use use)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.robot = &robot;
  ChainIkOptions options;
  options.position_tolerance_m = kPositionToleranceM;
  options.orientation_tolerance_rad = kOrientationToleranceRad;
  if (robot.model == KinematicsModel::kGifuHand) {
    if (part.empty()) {
      throw InputError(robot.source_file +
                       ": a hand needs --finger (thumb, index, middle, ring, little)");
    }
    s.position_only_part = true;
    if (part == "thumb") {
      s.chain = &robot.hand.thumb;
      for (const auto& j : s.chain->joints()) {
        names_.push_back(j.name);
      }
    } else {
      const FingerPlacement* found = nullptr;
      for (const auto& f : robot.hand.fingers) {
        if (f.name == part) {
          found = &f;
        }
      }
      if (found == nullptr) {
        std::string known = "thumb";
        for (const auto& f : robot.hand.fingers) {
          known += ", " + f.name;
        }
        throw InputError(robot.source_file + ": no finger '" + part + "' (known: " + known + ")");
      }
      s.T_hand_finger = found->T_hand_finger;
      s.T_finger_hand = found->T_hand_finger.inverse();
      s.finger = &robot.hand.finger;
      if (use == Use::kSolve) {
        FingerRefineOptions refine;
        refine.reachable_tolerance_m = kPositionToleranceM;
        s.table = std::make_unique<FingerIkTable>(robot.hand.finger, robot.hand.table, refine);
      }
      names_ = fingerActuatorNames(part);
    }
  } else {
    if (!part.empty()) {
      throw InputError(robot.source_file + ": --finger applies to a hand, not to " + robot.name);
    }
    s.chain = &robot.chain;
    for (const auto& j : s.chain->joints()) {
      names_.push_back(j.name);
    }
    if (robot.model == KinematicsModel::kUr) {
      s.ur.emplace(robot.chain);
    }
  }
  if (s.chain != nullptr) {
    ChainIkOptions local = options;
    local.max_restarts = 0;
    s.pose_solver = std::make_unique<ChainIkSolver>(*s.chain, options);
    s.local_pose_solver = std::make_unique<ChainIkSolver>(*s.chain, local);
    options.position_only = true;
    local.position_only = true;
    s.position_solver = std::make_unique<ChainIkSolver>(*s.chain, options);
    s.local_position_solver = std::make_unique<ChainIkSolver>(*s.chain, local);
  }
}

RobotIk::~RobotIk() = default;

Eigen::VectorXd RobotIk::defaultSeed() const {
  Eigen::VectorXd lo;
  Eigen::VectorXd hi;
  if (impl_->finger != nullptr) {
    lo = impl_->finger->lower_rad;
    hi = impl_->finger->upper_rad;
  } else {
    lo = impl_->chain->lower();
    hi = impl_->chain->upper();
  }
  Eigen::VectorXd seed = (lo + hi) / 2;
  for (Eigen::Index i = 0; i < seed.size(); ++i) {
    if (lo[i] <= 0.0 && hi[i] >= 0.0 && !impl_->position_only_part) {
      seed[i] = 0.0;
    }
  }
  return seed;
}

double RobotIk::tableBuildSeconds() const {
  return impl_->table ? impl_->table->buildSeconds() : 0.0;
}
std::size_t RobotIk::tableMemoryBytes() const {
  return impl_->table ? impl_->table->memoryBytes() : 0;
}

Pose RobotIk::forward(const Eigen::VectorXd& q_rad) const {
  if (impl_->finger != nullptr) {
    Pose tip = Pose::Identity();
    tip.translation() = impl_->T_hand_finger * fingerTip(*impl_->finger, q_rad);
    return tip;
  }
  return impl_->chain->forward(toJoint(q_rad));
}

IkAnswer RobotIk::solve(const Target& target, const Eigen::VectorXd* seed) const {
  return solveWith(target, seed, true);
}

IkAnswer RobotIk::solveLocal(const Target& target, const Eigen::VectorXd& seed) const {
  return solveWith(target, &seed, false);
}

IkAnswer RobotIk::solveWith(const Target& target, const Eigen::VectorXd* seed,
                            bool restarts) const {
  const Impl& s = *impl_;
  if (seed != nullptr && seed->size() != dof()) {
    throw InputError("--seed: expected " + std::to_string(dof()) + " joint angles (rad), got " +
                     std::to_string(seed->size()));
  }
  if (target.has_orientation && s.position_only_part) {
    throw InputError("--target: a Gifu finger or thumb takes a position x,y,z only");
  }
  if (s.finger != nullptr && !s.table) {
    throw std::logic_error("RobotIk: built for forward kinematics only (Use::kForwardOnly)");
  }
  IkAnswer answer;
  if (s.table) {
    const Eigen::Vector3d local = s.T_finger_hand * target.pose.translation();
    const FingerIkResult r = seed == nullptr ? s.table->solve(local)
                             : restarts      ? s.table->solveFrom(local, *seed)
                                             : s.table->refine(local, *seed);
    answer.q_rad = r.q_rad;
    answer.position_error_m = r.error_m;
    answer.reachable = r.reachable;
    answer.table_index = r.table_index;
    return answer;
  }
  const Eigen::VectorXd start = seed != nullptr ? *seed : defaultSeed();
  if (s.ur && target.has_orientation) {
    const UrSolutions all = s.ur->solveAll(target.pose, start[5]);
    double best = INFINITY;
    for (int k = 0; k < all.count; ++k) {
      UrJoints q = all.q[static_cast<std::size_t>(k)];
      if (!s.ur->fitToLimits(q, start.head<6>())) {
        continue;
      }
      answer.all_q_rad.emplace_back(q);
      const double d = (q - start.head<6>()).norm();
      if (d < best) {
        best = d;
        answer.q_rad = q;
      }
    }
    if (!answer.all_q_rad.empty()) {
      const Pose back = s.chain->forward(toJoint(answer.q_rad));
      answer.position_error_m = (back.translation() - target.pose.translation()).norm();
      answer.orientation_error_rad = rotationDistance(back.linear(), target.pose.linear());
      answer.reachable = answer.position_error_m < kPositionToleranceM &&
                         answer.orientation_error_rad < kOrientationToleranceRad;
      return answer;
    }
    // No closed-form solution inside the limits: report the numerical best effort.
  }
  const ChainIkSolver& solver = target.has_orientation
                                    ? (restarts ? *s.pose_solver : *s.local_pose_solver)
                                    : (restarts ? *s.position_solver : *s.local_position_solver);
  const ChainIkResult r = solver.solve(target.pose, toJoint(start));
  answer.q_rad = r.q;
  answer.position_error_m = r.position_error_m;
  answer.orientation_error_rad = r.orientation_error_rad;
  answer.reachable = r.success;
  return answer;
}

}  // namespace skillsynth::host::kinematics
