#include "skillsynth/host/console/tape_session.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/traj/robot_limits.hpp"

namespace skillsynth::host::console {

TapeSession::TapeSession(std::vector<std::string> joints, std::optional<hal::RobotConfig> robot)
    : joints_(std::move(joints)), robot_(std::move(robot)) {}

void TapeSession::load(Recording recording, const std::string& name) {
  std::vector<int> column_of(joints_.size(), -1);
  for (std::size_t c = 0; c < recording.columns.size(); ++c) {
    const std::string joint = jointName(recording.columns[c]);
    const auto it = std::find(joints_.begin(), joints_.end(), joint);
    if (it == joints_.end()) {
      throw InputError(locate(name, 0,
                              "column " + std::to_string(c + 2) + " ('" + recording.columns[c] +
                                  "') is not a joint of the controller"));
    }
    column_of[static_cast<std::size_t>(it - joints_.begin())] = static_cast<int>(c);
  }
  recording_ = std::move(recording);
  name_ = name;
  column_of_joint_ = std::move(column_of);
  prepared_.reset();
  ++version_;
}

void TapeSession::prepare(const TapeOptions& options) {
  if (!recording_) {
    throw InputError("tape: load a tape first");
  }
  if (!(options.speedup >= 0.1 && options.speedup <= 10.0)) {
    throw InputError("tape: speedup " + std::to_string(options.speedup) + " outside 0.1..10");
  }
  traj::PrepareOptions p;
  p.speedup = options.speedup;
  p.smooth = options.smooth;
  p.kicks = options.kicks;
  p.loop = options.loop;
  traj::PreparedRecording prepared = traj::prepareRecording(*recording_, name_, p, false);
  const Eigen::MatrixXd rad = valuesRad(prepared.output);
  if (robot_) {
    std::vector<std::string> names;
    for (const std::string& c : prepared.output.columns) {
      names.push_back(jointName(c));
    }
    const traj::LimitCheck check =
        traj::checkRobotLimits(names, prepared.trajectory.t_s, rad, *robot_, options.loop);
    if (check.first) {
      // What the controller refuses sample by sample (position) or faults
      // on (velocity), as prepare --robot.
      const auto& v = *check.first;
      throw InputError(locate(name_, 0,
                              "prepared, joint " + v.joint + " leaves its " + v.quantity +
                                  " limit at t = " + std::to_string(v.t_s) + " s (" +
                                  std::to_string(v.value) + ", limit " + std::to_string(v.limit) +
                                  "); the controller would refuse it"));
    }
  }
  prepared_ = std::move(prepared);
  prepared_rad_ = rad;
  options_ = options;
  ++version_;
}

std::size_t TapeSession::samples() const {
  return prepared_ ? static_cast<std::size_t>(prepared_rad_.rows()) : 0;
}

double TapeSession::rateHz() const {
  return prepared_ ? prepared_->trajectory.output_rate_hz : 0.0;
}

std::vector<double> TapeSession::sample(std::size_t k, const std::vector<double>& held_rad) const {
  std::vector<double> q(joints_.size(), 0.0);
  const auto row = static_cast<Eigen::Index>(std::min(k, samples() - 1));
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const int c = column_of_joint_[j];
    q[j] = c >= 0 ? prepared_rad_(row, c) : (j < held_rad.size() ? held_rad[j] : 0.0);
  }
  return q;
}

nlohmann::json TapeSession::summary() const {
  nlohmann::json j{{"loaded", loaded()}, {"prepared", prepared()}, {"version", version_}};
  if (!recording_) {
    return j;
  }
  j["name"] = name_;
  j["input_samples"] = recording_->sampleCount();
  j["joints"] = recording_->jointCount();
  std::size_t held = 0;
  for (const int c : column_of_joint_) {
    held += c < 0 ? 1 : 0;
  }
  j["held_joints"] = held;
  if (prepared_) {
    const auto& t = prepared_->trajectory;
    j["input_rate_hz"] = t.input_rate_hz;
    j["samples"] = samples();
    j["rate_hz"] = t.output_rate_hz;
    j["duration_s"] = t.outputDurationS();
    j["kicks"] = t.kicks.size();
    j["warnings"] = t.warnings;
    j["options"] = {{"speedup", options_.speedup},
                    {"smooth", options_.smooth},
                    {"kicks", options_.kicks},
                    {"loop", options_.loop}};
  }
  return j;
}

nlohmann::json TapeSession::plot(std::size_t max_points) const {
  nlohmann::json j{{"version", version_}, {"prepared", prepared()}};
  if (!recording_) {
    return j;
  }
  const bool p = prepared();
  const Recording& rec = p ? prepared_->output : *recording_;
  const Eigen::MatrixXd rad = p ? prepared_rad_ : valuesRad(*recording_);
  const auto n = static_cast<std::size_t>(rad.rows());
  const std::size_t step =
      std::max<std::size_t>(1, (n + max_points - 1) / std::max<std::size_t>(max_points, 1));
  nlohmann::json t = nlohmann::json::array();
  for (std::size_t i = 0; i < n; i += step) {
    t.push_back(p ? prepared_->trajectory.t_s[static_cast<Eigen::Index>(i)] : rec.t_s[i]);
  }
  nlohmann::json series = nlohmann::json::array();
  for (Eigen::Index c = 0; c < rad.cols(); ++c) {
    nlohmann::json v = nlohmann::json::array();
    for (std::size_t i = 0; i < n; i += step) {
      v.push_back(rad(static_cast<Eigen::Index>(i), c));
    }
    series.push_back(
        {{"joint", jointName(rec.columns[static_cast<std::size_t>(c)])}, {"rad", std::move(v)}});
  }
  j["t"] = std::move(t);
  j["series"] = std::move(series);
  nlohmann::json kicks = nlohmann::json::array();
  if (p && options_.kicks) {
    for (const auto& k : prepared_->trajectory.kicks) {
      kicks.push_back(k.start_s);
    }
  }
  j["kicks_s"] = std::move(kicks);
  return j;
}

}  // namespace skillsynth::host::console
