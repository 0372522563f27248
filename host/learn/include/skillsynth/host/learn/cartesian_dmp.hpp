#pragma once
// Cartesian DMP: a position DMP (dmp.hpp) and an orientation DMP on unit
// quaternions, in the formulation of dfki-ric/movement_primitives
// (movement_primitives.dmp.CartesianDMP, after Ude, Nemec, Petric, Morimoto,
// "Orientation in Cartesian space dynamic movement primitives", ICRA 2014,
// Eq. 16). Facts taken from its documentation and source (read, not copied):
//   tau^2 omega' = alpha_y (beta_y log(g * conj(q)) - tau omega) + f(z),
// log(.) the rotation vector (angle times axis, angle in [0, pi]) of the
// quaternion difference, omega the angular velocity in the world frame; the
// quaternion is integrated by Euler steps of int_dt (default 1 ms) inside
// every output step, q <- exp(int_dt omega) * q (left multiplication), the
// forcing term evaluated at the end of each substep. Imitation: angular
// velocities from the quaternions by pytransform3d's quaternion_gradient
// (central rotation differences inside, one-sided at the ends), divided by
// the time step; the final angular velocity zero unless allow_final_velocity;
// angular accelerations by central differences of those, the last zero;
// forces tau^2 omega' - alpha_y (beta_y log(g * conj(q_t)) - tau omega);
// weights by (ridge) least squares on the same basis as the position DMP.
// Both parts share one phase (reaching 0.01 at the execution time).
// Non-RT host code; any thread.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "skillsynth/host/learn/dmp.hpp"

namespace skillsynth::host::learn {

/// Rotation vector of a * conj(b) (the rotation taking b to a, world frame),
/// with angle in [0, pi]: the same for q and -q.
[[nodiscard]] Eigen::Vector3d quaternionDifference(const Eigen::Quaterniond& a,
                                                   const Eigen::Quaterniond& b);

/// exp of a rotation vector: the unit quaternion of angle |v| about v.
[[nodiscard]] Eigen::Quaterniond quaternionFromRotationVector(const Eigen::Vector3d& v);

struct CartesianDmp {
  Dmp position;  ///< 3 dimensions (x, y, z), movement_primitives DMP
  DmpParameters parameters;
  double execution_time_s = 1.0;
  Eigen::Quaterniond start_orientation = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond goal_orientation = Eigen::Quaterniond::Identity();
  Eigen::MatrixXd orientation_weights;  ///< 3 x weights_per_dimension

  /// The orientation forcing term at phase z (3 values).
  [[nodiscard]] Eigen::Vector3d orientationForcing(double z) const;
};

/// Imitates positions (steps x 3, m) and orientations (one unit quaternion
/// per step; q and -q alike) sampled at times t_s (strictly increasing, at
/// least 3). Throws std::invalid_argument on bad sizes, times or a quaternion
/// whose norm is not 1 within 1e-6.
[[nodiscard]] CartesianDmp imitateCartesianDmp(const std::vector<double>& t_s,
                                               const Eigen::MatrixXd& positions,
                                               const std::vector<Eigen::Quaterniond>& orientations,
                                               const DmpParameters& parameters = {});

struct CartesianDmpRolloutOptions {
  Eigen::VectorXd start_position;  ///< empty: the imitated start
  Eigen::VectorXd goal_position;   ///< empty: the imitated goal
  bool start_orientation_given = false;
  Eigen::Quaterniond start_orientation = Eigen::Quaterniond::Identity();
  bool goal_orientation_given = false;
  Eigen::Quaterniond goal_orientation = Eigen::Quaterniond::Identity();
  double execution_time_s = 0.0;  ///< 0: the imitated duration
  double run_time_s = 0.0;        ///< 0: the execution time
  double dt_s = 0.01;             ///< output step
  double int_dt_s = 0.001;        ///< Euler substep of the orientation
};

struct CartesianDmpRollout {
  std::vector<double> t_s;
  Eigen::MatrixXd positions;                     ///< steps x 3
  std::vector<Eigen::Quaterniond> orientations;  ///< unit quaternions
  Eigen::MatrixXd angular_velocity_rad_s;        ///< steps x 3, world frame
};

/// Open-loop rollout from rest: the position part as rolloutDmp (RK4), the
/// orientation by the Euler substeps above. Throws std::invalid_argument on
/// bad sizes or times.
[[nodiscard]] CartesianDmpRollout rolloutCartesianDmp(
    const CartesianDmp& dmp, const CartesianDmpRolloutOptions& options = {});

/// As JSON text (format "skillsynth-cartesian-dmp-1": the position DMP as
/// dmpToJson writes it, the orientations as w, x, y, z), and back (throws
/// InputError naming `source`).
[[nodiscard]] std::string cartesianDmpToJson(const CartesianDmp& dmp);
[[nodiscard]] CartesianDmp cartesianDmpFromJson(const std::string& text, const std::string& source);

}  // namespace skillsynth::host::learn
