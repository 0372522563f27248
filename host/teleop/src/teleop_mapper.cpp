#include "skillsynth/host/teleop/teleop_mapper.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/teleop/hand_fingertips.hpp"

namespace skillsynth::host::teleop {

struct TeleopMapper::Finger {
  std::unique_ptr<kinematics::RobotIk> ik;
  std::vector<std::size_t> joints;  ///< controller index of each IK joint
  std::unique_ptr<FingerTracker> tracker;
  std::uint32_t tip_id = 0;
};

TeleopMapper::TeleopMapper(const kinematics::RobotKinematics& robot, TeleopMapConfig config,
                           std::vector<std::string> joint_names, std::vector<JointLimit> limits,
                           std::vector<double> start_rad)
    : config_(std::move(config)),
      names_(std::move(joint_names)),
      limits_(std::move(limits)),
      out_(std::move(start_rad)) {
  if (limits_.size() != names_.size() || out_.size() != names_.size()) {
    throw std::invalid_argument("TeleopMapper: joint names, limits and start differ in size");
  }
  // The start is a measured posture: a joint resting against its stop (the
  // simulated hand's fingers under gravity) reads a little past its range,
  // and the controller refuses any setpoint with a joint outside it, so the
  // joints no finger drives are sent within their limits too.
  for (std::size_t j = 0; j < out_.size(); ++j) {
    const double v = std::isfinite(out_[j]) ? out_[j] : 0.0;
    out_[j] = std::clamp(v, limits_[j].min_rad, limits_[j].max_rad);
  }
  for (const FingerBinding& b : config_.fingers) {
    auto f = std::make_unique<Finger>();
    f->ik = std::make_unique<kinematics::RobotIk>(robot, b.finger);
    f->tip_id = b.tip_id;
    Eigen::VectorXd q0(f->ik->dof());
    for (int k = 0; k < f->ik->dof(); ++k) {
      const std::string& joint = f->ik->jointNames()[static_cast<std::size_t>(k)];
      const auto it = std::find(names_.begin(), names_.end(), joint);
      if (it == names_.end()) {
        throw InputError("teleop: finger " + b.finger + " drives joint '" + joint +
                         "', which the controller does not have");
      }
      const auto j = static_cast<std::size_t>(it - names_.begin());
      f->joints.push_back(j);
      q0[k] = out_[j];
    }
    f->tracker = std::make_unique<FingerTracker>(b.finger, *f->ik, q0, config_.policy);
    fingers_.push_back(std::move(f));
  }
  targets_mm_.assign(fingers_.size(), Eigen::Vector3d::Constant(NAN));
}

TeleopMapper::~TeleopMapper() = default;

const std::vector<double>& TeleopMapper::onFrame(const MarkerPacket& packet, double dt_s) {
  ++counters_.frames;
  std::vector<std::uint32_t> tip_ids;
  for (const auto& f : fingers_) {
    tip_ids.push_back(f->tip_id);
  }
  const HandFingertips tips = fingertipsInHandFrame(packet, config_.base_ids, tip_ids);
  if (!tips.hand_frame) {
    ++counters_.base_occluded;
  }
  std::vector<std::optional<Eigen::Vector3d>> targets(fingers_.size());
  for (std::size_t i = 0; i < fingers_.size(); ++i) {
    if (tips.tips_mm[i]) {
      const Eigen::RowVector4d g = tips.tips_mm[i]->homogeneous().transpose() * config_.m;
      if (std::abs(g[3]) > 1e-12) {
        targets[i] = g.head<3>().transpose() / g[3];
      }
    }
  }
  return advance(targets, dt_s);
}

const std::vector<double>& TeleopMapper::onMissingFrame(double dt_s) {
  return advance({}, dt_s);
}

const std::vector<double>& TeleopMapper::advance(
    const std::vector<std::optional<Eigen::Vector3d>>& targets, double dt_s) {
  const double dt = std::clamp(std::isfinite(dt_s) ? dt_s : 0.0, 1e-3, 0.5);
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < fingers_.size(); ++i) {
    Finger& f = *fingers_[i];
    if (targets.empty()) {  // no frame at all
      targets_mm_[i] = Eigen::Vector3d::Constant(NAN);
      f.tracker->stepWithoutFrame(counters_);
      continue;
    }
    targets_mm_[i] = targets[i] ? *targets[i] : Eigen::Vector3d::Constant(NAN);
    (void)f.tracker->step(targets[i], counters_);
  }
  last_ik_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // The robot's limits, on what is actually sent; the tracker continues from it.
  for (auto& fp : fingers_) {
    Finger& f = *fp;
    Eigen::VectorXd q = f.tracker->posture();
    bool changed = false;
    for (std::size_t k = 0; k < f.joints.size(); ++k) {
      const std::size_t j = f.joints[k];
      const JointLimit& l = limits_[j];
      const auto kk = static_cast<Eigen::Index>(k);
      double v = q[kk];
      if (!std::isfinite(v)) {
        ++counters_.non_finite;
        v = out_[j];
      }
      const double step_max = l.velocity_max_rad_s * dt;
      const double stepped = std::clamp(v, out_[j] - step_max, out_[j] + step_max);
      if (stepped != v) {
        ++counters_.velocity_limited;
      }
      const double limited = std::clamp(stepped, l.min_rad, l.max_rad);
      if (limited != stepped) {
        ++counters_.joint_limited;
      }
      changed = changed || limited != q[kk];
      q[kk] = limited;
      out_[j] = limited;
    }
    if (changed) {
      f.tracker->setPosture(q);
    }
  }
  return out_;
}

}  // namespace skillsynth::host::teleop
