#include "skillsynth/host/traj/robot_limits.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace skillsynth::host::traj {

LimitCheck checkRobotLimits(const std::vector<std::string>& joints, const Eigen::VectorXd& t_s,
                            const Eigen::MatrixXd& values_rad, const hal::RobotConfig& robot,
                            bool loop, double acceleration_max_rad_s2) {
  if (static_cast<Eigen::Index>(joints.size()) != values_rad.cols() ||
      t_s.size() != values_rad.rows()) {
    throw std::invalid_argument("checkRobotLimits: sizes of names, times and values differ");
  }
  LimitCheck check;
  const Eigen::Index n = values_rad.rows();
  const double dt = n > 1 ? (t_s[n - 1] - t_s[0]) / static_cast<double>(n - 1) : 0.0;
  const auto note = [&](const std::string& joint, Eigen::Index m, const char* what, double value,
                        double limit) {
    const double t = t_s[std::min(m, n - 1)];
    if (!check.first || t < check.first->t_s) {
      check.first = LimitViolation{joint, t, what, value, limit};
    }
  };
  for (std::size_t c = 0; c < joints.size(); ++c) {
    const auto it = std::find_if(robot.actuators.begin(), robot.actuators.end(),
                                 [&](const hal::ActuatorConfig& a) { return a.name == joints[c]; });
    if (it == robot.actuators.end()) {
      throw std::invalid_argument("joint '" + joints[c] + "' is not an actuator of robot '" +
                                  robot.name + "' (" + robot.source_file + ")");
    }
    const hal::LimitsConfig& lim = it->limits;
    const Eigen::VectorXd q = values_rad.col(static_cast<Eigen::Index>(c));
    JointPeaks p;
    p.joint = joints[c];
    p.position_min_rad = q.minCoeff();
    p.position_max_rad = q.maxCoeff();
    for (Eigen::Index m = 0; m < n; ++m) {
      if (q[m] < lim.position_min_rad) {
        note(p.joint, m, "position", q[m], lim.position_min_rad);
        break;
      }
      if (q[m] > lim.position_max_rad) {
        note(p.joint, m, "position", q[m], lim.position_max_rad);
        break;
      }
    }
    if (dt > 0.0) {
      // Looped, sample n is sample 0 again.
      const Eigen::Index intervals = loop ? n : n - 1;
      const auto at = [&](Eigen::Index m) { return q[m % n]; };
      bool v_noted = false;
      bool a_noted = false;
      for (Eigen::Index m = 1; m <= intervals; ++m) {
        const double v = (at(m) - at(m - 1)) / dt;
        p.velocity_max_rad_s = std::max(p.velocity_max_rad_s, std::abs(v));
        if (!v_noted && std::abs(v) > lim.velocity_max_rad_s) {
          note(p.joint, m, "velocity", v, lim.velocity_max_rad_s);
          v_noted = true;
        }
      }
      const Eigen::Index acc_last = loop ? n : n - 2;
      for (Eigen::Index m = 1; m <= acc_last; ++m) {
        const double acc = (at(m + 1) - 2.0 * at(m) + at(m - 1)) / (dt * dt);
        p.acceleration_max_rad_s2 = std::max(p.acceleration_max_rad_s2, std::abs(acc));
        if (!a_noted && acceleration_max_rad_s2 > 0.0 && std::abs(acc) > acceleration_max_rad_s2) {
          note(p.joint, m, "acceleration", acc, acceleration_max_rad_s2);
          a_noted = true;
        }
      }
    }
    check.peaks.push_back(p);
  }
  return check;
}

}  // namespace skillsynth::host::traj
