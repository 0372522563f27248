#include "skillsynth/host/learn/embodiment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace skillsynth::host::learn {
namespace {

constexpr double kPi = 3.141592653589793;

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string fmt(const char* spec, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, spec, v);
  return buf;
}

/// Sum over samples and joints of |k-th difference| of q (rows = samples).
double differenceSum(const Eigen::MatrixXd& q, int order) {
  Eigen::MatrixXd d = q;
  for (int k = 0; k < order && d.rows() > 0; ++k) {
    d = (d.bottomRows(d.rows() - 1) - d.topRows(d.rows() - 1)).eval();
  }
  return d.rows() > 0 ? d.cwiseAbs().sum() : 0.0;
}

/// The free parameters as a vector in [0, 1]^k and back.
struct ParameterCoding {
  bool offset = true;
  bool rotation = false;
  bool scale = false;
  double reach_m = 1.0;
  EmbodimentParameters fixed;

  [[nodiscard]] int size() const { return (offset ? 3 : 0) + (rotation ? 3 : 0) + (scale ? 1 : 0); }

  [[nodiscard]] EmbodimentParameters decode(const Eigen::VectorXd& u) const {
    EmbodimentParameters p = fixed;
    Eigen::Index i = 0;
    if (offset) {
      for (int k = 0; k < 3; ++k) {
        p.offset_m[k] = -reach_m + 2.0 * reach_m * u[i++];
      }
    }
    if (rotation) {
      for (int k = 0; k < 3; ++k) {
        p.euler_rad[k] = -kPi + 2.0 * kPi * u[i++];
      }
    }
    if (scale) {
      p.scale = u[i++];
    }
    return p;
  }

  [[nodiscard]] Eigen::VectorXd encode(const EmbodimentParameters& p) const {
    Eigen::VectorXd u(size());
    Eigen::Index i = 0;
    if (offset) {
      for (int k = 0; k < 3; ++k) {
        u[i++] = std::clamp((p.offset_m[k] + reach_m) / (2.0 * reach_m), 0.0, 1.0);
      }
    }
    if (rotation) {
      for (int k = 0; k < 3; ++k) {
        u[i++] = std::clamp((p.euler_rad[k] + kPi) / (2.0 * kPi), 0.0, 1.0);
      }
    }
    if (scale) {
      u[i++] = std::clamp(p.scale, 0.0, 1.0);
    }
    return u;
  }
};

PoseTrajectory subsample(const PoseTrajectory& demo, int max_samples) {
  if (max_samples < 4 || static_cast<int>(demo.size()) <= max_samples) {
    return demo;
  }
  PoseTrajectory s;
  const double step = static_cast<double>(demo.size() - 1) / (max_samples - 1);
  for (int k = 0; k < max_samples; ++k) {
    const auto i = static_cast<std::size_t>(std::lround(k * step));
    s.t_s.push_back(demo.t_s[i]);
    s.poses.push_back(demo.poses[i]);
  }
  return s;
}

}  // namespace

EmbodimentObjectiveTerms evaluateEmbodiment(const PoseTrajectory& mapped,
                                            const EmbodimentTarget& target, const TrajectoryIk& ik,
                                            const EmbodimentWeights& w, Eigen::MatrixXd& q_rad,
                                            std::vector<char>& reachable) {
  const auto n = static_cast<Eigen::Index>(mapped.size());
  const int dof = target.dof();
  q_rad.resize(n, dof);
  reachable.assign(mapped.size(), 0);
  Eigen::VectorXd seed = ik.defaultSeed();
  Eigen::VectorXd q(dof);
  EmbodimentObjectiveTerms t;
  int reached = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& pose = mapped.poses[static_cast<std::size_t>(i)];
    const bool ok = i == 0 ? ik.solveFirst(pose, q) : ik.solve(pose, seed, q);
    reachable[static_cast<std::size_t>(i)] = ok ? 1 : 0;
    reached += ok ? 1 : 0;
    q_rad.row(i) = q.transpose();
    if (ok) {
      seed = q;  // an unreachable pose does not move the seed
    }
    if (checkSelfCollision(target.capsules, target.kinematics.chain, q).colliding) {
      ++t.collisions;
    }
  }
  const Eigen::MatrixXd p = positions(mapped);
  t.reachable_fraction = n > 0 ? static_cast<double>(reached) / static_cast<double>(n) : 0.0;
  t.reachability = std::exp(10.0 / static_cast<double>(n) * reached);
  t.velocity = differenceSum(q_rad, 1);
  t.acceleration = differenceSum(q_rad, 2);
  t.jerk = differenceSum(q_rad, 3);
  t.distance = n > 0 ? p.row(n - 1).norm() : 0.0;
  t.height = p.col(2).sum();
  t.size = (p.colwise().maxCoeff() - p.colwise().minCoeff()).sum();
  t.value = t.reachability - w.velocity * t.velocity - w.acceleration * t.acceleration -
            w.jerk * t.jerk - w.collision * t.collisions - w.distance * t.distance +
            w.height * t.height + w.size * t.size;
  return t;
}

EmbodimentResult embodyTrajectory(const PoseTrajectory& demo, const EmbodimentTarget& target,
                                  const EmbodimentOptions& options,
                                  const CmaProgressCallback& progress) {
  const auto t_start = std::chrono::steady_clock::now();
  if (demo.size() < 4 || demo.t_s.size() != demo.size()) {
    throw std::invalid_argument("embodiment: need at least 4 poses, one time per pose");
  }
  for (std::size_t i = 1; i < demo.size(); ++i) {
    if (!(demo.t_s[i] > demo.t_s[i - 1])) {
      throw std::invalid_argument("embodiment: times must increase strictly");
    }
  }
  ParameterCoding coding;
  coding.offset = options.free_offset;
  coding.rotation = options.free_rotation;
  coding.scale = options.free_scale;
  coding.reach_m = target.reach_m > 0.0 ? target.reach_m : 1.0;
  coding.fixed = options.initial;
  if (!options.initial_offset_given) {
    coding.fixed.offset_m = Eigen::Vector3d(0.4 * coding.reach_m, 0.0, 0.2 * coding.reach_m);
  }
  if (coding.size() == 0) {
    throw std::invalid_argument("embodiment: no free parameter");
  }
  const TrajectoryIk ik(target, options.ik_restarts, options.first_pose_restarts);
  const PoseTrajectory coarse = subsample(demo, options.objective_samples);

  CmaEsOptions cma = options.cma;
  cma.lower = Eigen::VectorXd::Zero(coding.size());
  cma.upper = Eigen::VectorXd::Ones(coding.size());
  cma.sigma0 = 0.15;  // of the normalised range
  if (cma.max_evaluations == 0) {
    cma.max_evaluations = 100L * (coding.size() + 1);
  }
  cma.tol_fun = std::max(cma.tol_fun, 1e-3);
  cma.tol_x = std::max(cma.tol_x, 1e-4);
  Eigen::MatrixXd q;
  std::vector<char> reachable;
  const auto objective = [&](const Eigen::VectorXd& u) {
    const PoseTrajectory mapped = applyEmbodimentMap(coarse, coding.decode(u));
    return -evaluateEmbodiment(mapped, target, ik, options.weights, q, reachable).value;
  };
  // A coarse look at the workspace before CMA-ES: from a start where no pose
  // is reachable, the reachability term is flat and only the height term
  // pulls, so the search drifts to the top corner of its box (UR5: 24 of 115
  // segments ended with no pose reached). The grid's best start avoids that.
  EmbodimentParameters start = coding.fixed;
  long grid_evaluations = 0;
  if (coding.offset && !options.initial_offset_given && options.start_grid >= 2) {
    double best_value = -INFINITY;
    const int g = options.start_grid;
    // The grid places the centre of the path's bounding box (not its first
    // pose): a 1 m approach movement starting at a grid point would leave the
    // workspace on one side.
    EmbodimentParameters at_origin = coding.fixed;
    at_origin.offset_m.setZero();
    const Eigen::MatrixXd rel = positions(applyEmbodimentMap(coarse, at_origin));
    const Eigen::Vector3d centre =
        0.5 * (rel.colwise().maxCoeff() + rel.colwise().minCoeff()).transpose();
    for (int ix = 0; ix < g; ++ix) {
      for (int iy = 0; iy < g; ++iy) {
        for (int iz = 0; iz < g; ++iz) {
          const auto frac = [g](int i, double lo, double hi) {
            return lo + (hi - lo) * static_cast<double>(i) / (g - 1);
          };
          EmbodimentParameters p = coding.fixed;
          p.offset_m = coding.reach_m * Eigen::Vector3d(frac(ix, 0.2, 0.5), frac(iy, -0.25, 0.25),
                                                        frac(iz, 0.05, 0.4)) -
                       centre;
          const double v = -objective(coding.encode(p));
          ++grid_evaluations;
          if (v > best_value) {
            best_value = v;
            start = p;
          }
        }
      }
    }
  }
  const CmaEsResult best = minimizeCmaEs(objective, coding.encode(start), cma, progress);

  EmbodimentResult r;
  r.evaluations = best.evaluations + grid_evaluations;
  r.optimisation_s = secondsSince(t_start);
  r.parameters = coding.decode(best.best_x);
  r.terms = evaluateEmbodiment(applyEmbodimentMap(coarse, r.parameters), target, ik,
                               options.weights, q, reachable);

  // Full rate: map, smooth positions, IK, smooth joints, check.
  r.mapped = applyEmbodimentMap(demo, r.parameters);
  r.samples = static_cast<int>(r.mapped.size());
  const int window = std::max(1, options.smoothing_window | 1);
  const Eigen::MatrixXd smooth_p = meanFilter(positions(r.mapped), window);
  for (std::size_t i = 0; i < r.mapped.size(); ++i) {
    r.mapped.poses[i].translation() = smooth_p.row(static_cast<Eigen::Index>(i)).transpose();
  }
  const auto& chain = target.kinematics.chain;
  const int dof = chain.dof();
  Eigen::MatrixXd q_raw(r.samples, dof);
  Eigen::VectorXd seed = ik.defaultSeed();
  Eigen::VectorXd qi(dof);
  int first_unreachable = -1;
  for (int i = 0; i < r.samples; ++i) {
    const auto& pose = r.mapped.poses[static_cast<std::size_t>(i)];
    const bool ok = i == 0 ? ik.solveFirst(pose, qi) : ik.solve(pose, seed, qi);
    q_raw.row(i) = qi.transpose();
    if (ok) {
      ++r.reachable;
      seed = qi;
    } else if (first_unreachable < 0) {
      first_unreachable = i;
    }
  }
  const auto time_at = [&](int i) { return r.mapped.t_s[static_cast<std::size_t>(i)]; };
  if (r.reachable < r.samples) {
    r.failures.push_back("unreachable: " + std::to_string(r.samples - r.reachable) + " of " +
                         std::to_string(r.samples) + " poses, the first at t = " +
                         fmt("%.3f", time_at(first_unreachable)) + " s");
  }
  r.q_rad = meanFilter(q_raw, window);
  r.achieved_m.resize(r.samples, 3);
  int first_collision = -1;
  std::string collision_pair;
  for (int i = 0; i < r.samples; ++i) {
    const kinematics::JointVector qj = r.q_rad.row(i).transpose();
    r.achieved_m.row(i) = chain.forward(qj).translation().transpose();
    r.max_deviation_m = std::max(r.max_deviation_m, (r.achieved_m.row(i) - smooth_p.row(i)).norm());
    const auto c = checkSelfCollision(target.capsules, chain, qj);
    if (c.colliding) {
      ++r.colliding;
      if (first_collision < 0) {
        first_collision = i;
        collision_pair = target.capsules.capsules[static_cast<std::size_t>(c.first)].name + " / " +
                         target.capsules.capsules[static_cast<std::size_t>(c.second)].name;
      }
    }
  }
  if (r.colliding > 0) {
    r.failures.push_back("self-collision: " + std::to_string(r.colliding) + " of " +
                         std::to_string(r.samples) + " configurations, the first at t = " +
                         fmt("%.3f", time_at(first_collision)) + " s (" + collision_pair + ")");
  }
  if (target.capsules.empty()) {
    r.unchecked.push_back("self-collision (no kinematics.collision capsules in the description)");
  }
  // Joint position limits.
  for (int j = 0; j < dof; ++j) {
    for (int i = 0; i < r.samples; ++i) {
      const double v = r.q_rad(i, j);
      if (v < chain.lower()[j] - 1e-9 || v > chain.upper()[j] + 1e-9) {
        r.failures.push_back("position: " + target.joint_names[static_cast<std::size_t>(j)] +
                             " at " + fmt("%.4f", v) + " rad, t = " + fmt("%.3f", time_at(i)) +
                             " s (limits " + fmt("%.4f", chain.lower()[j]) + " .. " +
                             fmt("%.4f", chain.upper()[j]) + ")");
        break;
      }
    }
  }
  // Velocity (forward differences) and acceleration (differences of those over
  // the mean interval).
  r.max_velocity_rad_s = Eigen::VectorXd::Zero(dof);
  r.max_acceleration_rad_s2 = Eigen::VectorXd::Zero(dof);
  std::vector<int> v_at(static_cast<std::size_t>(dof), -1);
  std::vector<int> a_at(static_cast<std::size_t>(dof), -1);
  for (int i = 0; i + 1 < r.samples; ++i) {
    const double dt = time_at(i + 1) - time_at(i);
    for (int j = 0; j < dof; ++j) {
      const double v = std::abs(r.q_rad(i + 1, j) - r.q_rad(i, j)) / dt;
      if (v > r.max_velocity_rad_s[j]) {
        r.max_velocity_rad_s[j] = v;
        v_at[static_cast<std::size_t>(j)] = i;
      }
      if (i + 2 < r.samples) {
        const double dt2 = time_at(i + 2) - time_at(i + 1);
        const double a = std::abs((r.q_rad(i + 2, j) - r.q_rad(i + 1, j)) / dt2 -
                                  (r.q_rad(i + 1, j) - r.q_rad(i, j)) / dt) /
                         (0.5 * (dt + dt2));
        if (a > r.max_acceleration_rad_s2[j]) {
          r.max_acceleration_rad_s2[j] = a;
          a_at[static_cast<std::size_t>(j)] = i + 1;
        }
      }
    }
  }
  for (int j = 0; j < dof; ++j) {
    const auto& name = target.joint_names[static_cast<std::size_t>(j)];
    if (target.velocity_max_rad_s.size() == dof &&
        r.max_velocity_rad_s[j] > target.velocity_max_rad_s[j]) {
      r.failures.push_back(
          "velocity: " + name + " reaches " + fmt("%.3f", r.max_velocity_rad_s[j]) +
          " rad/s at t = " + fmt("%.3f", time_at(v_at[static_cast<std::size_t>(j)])) +
          " s (limit " + fmt("%.3f", target.velocity_max_rad_s[j]) + ")");
    }
    if (target.acceleration_max_rad_s2.size() == dof &&
        r.max_acceleration_rad_s2[j] > target.acceleration_max_rad_s2[j]) {
      r.failures.push_back(
          "acceleration: " + name + " reaches " + fmt("%.3f", r.max_acceleration_rad_s2[j]) +
          " rad/s^2 at t = " + fmt("%.3f", time_at(a_at[static_cast<std::size_t>(j)])) +
          " s (limit " + fmt("%.3f", target.acceleration_max_rad_s2[j]) + ")");
    }
  }
  if (target.velocity_max_rad_s.size() != dof) {
    r.unchecked.push_back("velocity (no HAL actuator limits in the description)");
  }
  if (target.acceleration_max_rad_s2.size() != dof) {
    r.unchecked.push_back(
        "acceleration (no kinematics.acceleration_max_rad_s2 in the description)");
  }
  r.total_s = secondsSince(t_start);
  return r;
}

}  // namespace skillsynth::host::learn
