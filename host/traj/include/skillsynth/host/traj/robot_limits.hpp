#pragma once
// `prepare --robot` (issue 9): a prepared trajectory is compared with the
// robot's joint limits before it is written, so prepare never writes what the
// controller would refuse sample by sample (position) or fault on (velocity).
//
// Non-RT only.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::host::traj {

/// The first sample at which a joint leaves a limit.
struct LimitViolation {
  std::string joint;     ///< actuator name
  double t_s = 0.0;      ///< output time
  std::string quantity;  ///< "position", "velocity" or "acceleration"
  double value = 0.0;    ///< rad, rad/s or rad/s^2
  double limit = 0.0;    ///< the bound it crossed, same unit
};

/// Peaks of one joint over the trajectory.
struct JointPeaks {
  std::string joint;
  double position_min_rad = 0.0;
  double position_max_rad = 0.0;
  double velocity_max_rad_s = 0.0;       ///< largest |dq/dt|
  double acceleration_max_rad_s2 = 0.0;  ///< largest |d2q/dt2|
};

struct LimitCheck {
  std::vector<JointPeaks> peaks;        ///< one per trajectory column
  std::optional<LimitViolation> first;  ///< earliest in time; nullopt: within every limit
};

/// Checks positions against [position_min_rad, position_max_rad], velocities
/// (differences of neighbouring samples, rad/s) against velocity_max_rad_s,
/// and accelerations (second differences) against `acceleration_max_rad_s2`
/// when it is > 0 (the robot description has no acceleration limit yet).
/// With `loop`, the wrap from the last sample to the first counts as one more
/// interval. `joints` are the trajectory's joint names (without unit suffix),
/// matched to the robot's actuators by name; throws std::invalid_argument
/// naming a joint the robot does not have.
[[nodiscard]] LimitCheck checkRobotLimits(const std::vector<std::string>& joints,
                                          const Eigen::VectorXd& t_s,
                                          const Eigen::MatrixXd& values_rad,
                                          const hal::RobotConfig& robot, bool loop,
                                          double acceleration_max_rad_s2 = 0.0);

}  // namespace skillsynth::host::traj
