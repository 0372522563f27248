#pragma once
// Embodiment mapping (BesMan): the map of embodiment_map.hpp whose free
// parameters (by default, as in the paper, only the offset b) CMA-ES chooses
// to maximise
//   exp(10 / (T + 1) sum_t r_t) - w_vel sum |dq| - w_acc sum |d2q| - w_jrk sum |d3q|
//   - w_coll sum c_t - w_dist ||p_T|| + w_height sum_t z_t + w_size sum_d (max_t p_dt - min_t p_dt)
// over the T + 1 samples p_t of the mapped trajectory (robot base frame, m):
// r_t = 1 when the pose is reachable (the project's IK), c_t = 1 when the
// configuration collides with itself (capsule model), dq, d2q, d3q the first,
// second and third differences of the joint trajectory per sample, summed
// over joints (rad). The result is smoothed with a mean filter in Cartesian
// space (positions before the IK) and in joint space, then checked against
// the target's joint position, velocity and acceleration limits and for
// self-collision; every failure is reported with its reason, nothing is clipped.
// Non-RT host code; one call per thread.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "skillsynth/host/learn/cma_es.hpp"
#include "skillsynth/host/learn/embodiment_map.hpp"
#include "skillsynth/host/learn/embodiment_target.hpp"

namespace skillsynth::host::learn {

/// The paper's weights.
struct EmbodimentWeights {
  double collision = 100.0;
  double velocity = 100.0;
  double acceleration = 10.0;
  double jerk = 1.0;
  double distance = 0.1;
  double height = 50.0;
  double size = 100.0;
};

struct EmbodimentOptions {
  EmbodimentWeights weights;
  bool free_offset = true;
  bool free_rotation = false;
  bool free_scale = false;
  /// Start of the search; the offset defaults to (0.4 reach, 0, 0.2 reach).
  EmbodimentParameters initial;
  bool initial_offset_given = false;
  /// The objective sees at most this many samples (uniformly subsampled).
  int objective_samples = 50;
  int smoothing_window = 5;      ///< mean filter, samples (odd; 1 = off)
  int ik_restarts = 2;           ///< numerical IK restarts per pose
  int first_pose_restarts = 16;  ///< restarts for the first pose (no neighbour to start from)
  /// CMA-ES starts from the best of a start_grid^3 grid of offsets that put
  /// the centre of the path's bounding box at x 0.2 .. 0.5, y -0.25 .. 0.25,
  /// z 0.05 .. 0.4 of the reach, unless the offset is given or fixed; below
  /// 2: from the default offset.
  int start_grid = 3;
  CmaEsOptions cma;  ///< seed, budget; sigma0 and bounds are set from the target
};

struct EmbodimentObjectiveTerms {
  double reachable_fraction = 0.0;
  double reachability = 0.0;  ///< exp(10 / (T + 1) sum r)
  double velocity = 0.0;      ///< sums of |differences| (rad), unweighted
  double acceleration = 0.0;
  double jerk = 0.0;
  int collisions = 0;
  double distance = 0.0;  ///< ||p_T|| (m)
  double height = 0.0;    ///< sum z (m)
  double size = 0.0;      ///< sum of extents (m)
  double value = 0.0;     ///< the weighted objective (to maximise)
};

/// Evaluates the objective on a mapped trajectory; fills `q_rad` (samples x dof)
/// and `reachable` with the IK of every sample.
[[nodiscard]] EmbodimentObjectiveTerms evaluateEmbodiment(
    const PoseTrajectory& mapped, const EmbodimentTarget& target, const TrajectoryIk& ik,
    const EmbodimentWeights& weights, Eigen::MatrixXd& q_rad, std::vector<char>& reachable);

struct EmbodimentResult {
  EmbodimentParameters parameters;
  EmbodimentObjectiveTerms terms;  ///< of the best parameters, on the objective's samples
  PoseTrajectory mapped;           ///< full rate, positions smoothed
  Eigen::MatrixXd q_rad;           ///< full rate, joint-smoothed, samples x dof
  Eigen::MatrixXd achieved_m;      ///< tool positions of q_rad (samples x 3)
  int samples = 0;
  int reachable = 0;  ///< of the smoothed mapped poses
  int colliding = 0;
  double max_deviation_m = 0.0;  ///< |achieved - mapped| after joint smoothing
  Eigen::VectorXd max_velocity_rad_s;
  Eigen::VectorXd max_acceleration_rad_s2;
  std::vector<std::string> failures;   ///< empty when the trajectory is executable
  std::vector<std::string> unchecked;  ///< limits the description does not give
  long evaluations = 0;
  double optimisation_s = 0.0;
  double total_s = 0.0;
  [[nodiscard]] bool ok() const { return failures.empty(); }
};

/// Maps `demo` onto `target`. Throws std::invalid_argument for a trajectory of
/// fewer than 4 samples, times that do not increase, or no free parameter.
[[nodiscard]] EmbodimentResult embodyTrajectory(const PoseTrajectory& demo,
                                                const EmbodimentTarget& target,
                                                const EmbodimentOptions& options = {},
                                                const CmaProgressCallback& progress = {});

}  // namespace skillsynth::host::learn
