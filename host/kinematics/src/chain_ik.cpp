#include "skillsynth/host/kinematics/chain_ik.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <random>

namespace skillsynth::host::kinematics {
namespace {

using ErrorVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

struct Residual {
  ErrorVector e;
  double position_m = 0.0;
  double orientation_rad = 0.0;
  [[nodiscard]] double cost() const { return e.squaredNorm(); }
};

Residual residual(const Pose& target, const Pose& current, bool position_only, double weight_m) {
  Residual r;
  const Eigen::Vector3d dp = target.translation() - current.translation();
  r.position_m = dp.norm();
  if (position_only) {
    r.e = dp;
    return r;
  }
  // Rotation error in the world frame, the frame of the Jacobian's angular rows.
  const Eigen::AngleAxisd aa(target.linear() * current.linear().transpose());
  r.orientation_rad = aa.angle();
  r.e.resize(6);
  r.e.head<3>() = dp;
  r.e.tail<3>() = weight_m * aa.angle() * aa.axis();
  return r;
}

}  // namespace

ChainIkSolver::ChainIkSolver(const DhChain& chain, const ChainIkOptions& options)
    : chain_(&chain), options_(options) {}

int ChainIkSolver::descend(const Pose& target, JointVector& q, double& position_error_m,
                           double& orientation_error_rad) const {
  const DhChain& chain = *chain_;
  const bool position_only = options_.position_only;
  const int rows = position_only ? 3 : 6;
  const double w = options_.orientation_weight_m;
  Pose current;
  ChainJacobian jacobian;
  chain.forwardWithJacobian(q, current, jacobian);
  Residual r = residual(target, current, position_only, w);
  double lambda = 1e-4;
  int iteration = 0;
  for (; iteration < options_.max_iterations; ++iteration) {
    if (r.position_m < options_.position_tolerance_m &&
        r.orientation_rad < options_.orientation_tolerance_rad) {
      break;
    }
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, kMaxChainDof> j =
        jacobian.topRows(rows);
    if (!position_only) {
      j.bottomRows(3) *= w;
    }
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6> a = j * j.transpose();
    bool improved = false;
    while (lambda < 1e6) {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6> damped = a;
      damped.diagonal().array() += lambda;
      const ErrorVector y = damped.ldlt().solve(r.e);
      JointVector candidate = q + j.transpose() * y;
      candidate = candidate.cwiseMax(chain.lower()).cwiseMin(chain.upper());
      Pose next;
      ChainJacobian next_jacobian;
      chain.forwardWithJacobian(candidate, next, next_jacobian);
      Residual next_r = residual(target, next, position_only, w);
      if (next_r.cost() < r.cost()) {
        q = candidate;
        r = next_r;
        jacobian = next_jacobian;
        lambda = std::max(lambda * 0.2, 1e-12);
        improved = true;
        break;
      }
      lambda *= 8.0;
    }
    if (!improved) {
      break;  // stalled: a local minimum or a joint limit in the way
    }
  }
  position_error_m = r.position_m;
  orientation_error_rad = r.orientation_rad;
  return iteration + 1;
}

ChainIkResult ChainIkSolver::solve(const Pose& target, const JointVector& seed) const {
  const DhChain& chain = *chain_;
  std::mt19937_64 rng(options_.random_seed);
  ChainIkResult best;
  best.position_error_m = INFINITY;
  best.orientation_error_rad = INFINITY;
  const auto score = [this](double p, double o) {
    return p + options_.orientation_weight_m * (options_.position_only ? 0.0 : o);
  };
  for (int attempt = 0; attempt <= options_.max_restarts; ++attempt) {
    JointVector q(chain.dof());
    if (attempt == 0) {
      q = seed.cwiseMax(chain.lower()).cwiseMin(chain.upper());
    } else {
      for (int i = 0; i < chain.dof(); ++i) {
        // Sample at most one turn: wider ranges only repeat the same postures.
        const double lo = std::max(chain.lower()[i], -M_PI);
        const double hi = std::min(chain.upper()[i], M_PI);
        std::uniform_real_distribution<double> uniform(std::min(lo, hi), std::max(lo, hi));
        q[i] = uniform(rng);
      }
    }
    double p_err = 0.0;
    double o_err = 0.0;
    best.iterations += descend(target, q, p_err, o_err);
    best.attempts = attempt + 1;
    if (score(p_err, o_err) < score(best.position_error_m, best.orientation_error_rad)) {
      best.q = q;
      best.position_error_m = p_err;
      best.orientation_error_rad = o_err;
    }
    best.success = best.position_error_m < options_.position_tolerance_m &&
                   best.orientation_error_rad < options_.orientation_tolerance_rad;
    if (best.success) {
      break;
    }
  }
  return best;
}

}  // namespace skillsynth::host::kinematics
