#pragma once
// Discrete dynamical movement primitives in the formulation of
// dfki-ric/movement_primitives (movement_primitives.dmp.DMP), which BesMan
// uses:
//   tau^2 y'' = alpha_y (beta_y (g - y) - tau y') + f(z),   alpha_y = 25, beta_y = 6.25,
//   z(t) = exp(-alpha_z (t - t0) / tau),  alpha_z = -ln(0.01): the phase reaches 0.01 at tau,
//   f(z) = z sum_i w_i psi_i(z) / sum_i psi_i(z),  psi_i(z) = exp(-h_i (z - c_i)^2),
// with c_i the phase at i tau / (K - 1) and h_i = -ln(0.8) / (c_{i+1} - c_i)^2
// (neighbouring Gaussians overlap at 0.8; the last takes its neighbour's width).
// The forcing term is not scaled by (g - y0), as in the reference. Weights by
// (ridge) least squares on the forces the demonstration needs. Each dimension
// is independent: joint angles or Cartesian coordinates alike.
// Non-RT host code; any thread.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace skillsynth::host::learn {

struct DmpParameters {
  double alpha_y = 25.0;
  double beta_y = 6.25;
  double final_phase = 0.01;  ///< phase value at the execution time
  int weights_per_dimension = 10;
  double overlap = 0.8;         ///< value of a Gaussian at its neighbour's centre
  double regularization = 0.0;  ///< ridge coefficient of the weight fit
  /// Imitation only (not stored with the DMP): keep the demonstration's final
  /// velocity instead of taking it as zero (the reference's allow_final_velocity).
  bool allow_final_velocity = false;
};

/// Phase z(t) for a movement starting at 0 and lasting execution_time_s.
[[nodiscard]] double dmpPhase(double t_s, double execution_time_s, double final_phase = 0.01);

/// The Gaussian basis in phase space (centres and widths, K each).
struct DmpBasis {
  Eigen::VectorXd centres;
  Eigen::VectorXd widths;
  /// Normalised activations times z (the design row of the regression), size K.
  [[nodiscard]] Eigen::VectorXd weightedActivations(double z) const;
};

/// Throws std::invalid_argument for fewer than 2 weights or overlap outside (0, 1).
[[nodiscard]] DmpBasis makeDmpBasis(const DmpParameters& parameters);

struct Dmp {
  DmpParameters parameters;
  std::vector<std::string> names;  ///< one per dimension (column names), may be empty
  double execution_time_s = 1.0;
  Eigen::VectorXd start;
  Eigen::VectorXd goal;
  Eigen::MatrixXd weights;  ///< dimensions x weights_per_dimension

  [[nodiscard]] int dimensions() const { return static_cast<int>(start.size()); }
  /// Forcing term f at phase z, one value per dimension.
  [[nodiscard]] Eigen::VectorXd forcing(double z) const;
};

/// Imitates a demonstration (steps x dimensions) sampled at times t_s
/// (strictly increasing, at least 3 samples): velocities and accelerations by
/// central differences (one-sided at the ends), the final velocity (unless
/// allow_final_velocity) and acceleration taken as zero, start and goal from the first and last
/// sample. Throws std::invalid_argument on bad sizes or times.
[[nodiscard]] Dmp imitateDmp(const std::vector<double>& t_s, const Eigen::MatrixXd& y,
                             const DmpParameters& parameters = {},
                             std::vector<std::string> names = {});

struct DmpRolloutOptions {
  Eigen::VectorXd start;          ///< empty: the imitated start
  Eigen::VectorXd goal;           ///< empty: the imitated goal
  double execution_time_s = 0.0;  ///< 0: the imitated duration
  double run_time_s = 0.0;        ///< 0: the execution time
  double dt_s = 0.01;
};

struct DmpRollout {
  std::vector<double> t_s;
  Eigen::MatrixXd y;   ///< steps x dimensions
  Eigen::MatrixXd yd;  ///< velocities
};

/// Integrates the DMP open loop from rest at the start with fourth-order
/// Runge-Kutta, one step per dt, at t = 0, dt, 2 dt, ... up to the run time.
/// As in the reference (dmp_step_rk4), the step from t_{k-1} to t_k evaluates
/// the forcing term at t_k, t_k + dt / 2 and t_k + dt, so rollouts agree with
/// it sample for sample. Throws std::invalid_argument on bad sizes or times.
[[nodiscard]] DmpRollout rolloutDmp(const Dmp& dmp, const DmpRolloutOptions& options = {});

/// The DMP as JSON text, and back (throws InputError naming `source`).
[[nodiscard]] std::string dmpToJson(const Dmp& dmp);
[[nodiscard]] Dmp dmpFromJson(const std::string& text, const std::string& source);

}  // namespace skillsynth::host::learn
