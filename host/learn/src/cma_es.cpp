#include "skillsynth/host/learn/cma_es.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace skillsynth::host::learn {

std::string cmaStopName(CmaStop reason) {
  switch (reason) {
    case CmaStop::kNone:
      return "none";
    case CmaStop::kTargetReached:
      return "target_f";
    case CmaStop::kMaxEvaluations:
      return "max_evaluations";
    case CmaStop::kTolFun:
      return "tol_fun";
    case CmaStop::kTolX:
      return "tol_x";
    case CmaStop::kCondition:
      return "condition";
    case CmaStop::kNoEffect:
      return "no_effect_axis";
    case CmaStop::kCallback:
      return "callback";
  }
  return "unknown";
}

int defaultCmaPopulation(int dimension) {
  return 4 + static_cast<int>(std::floor(3.0 * std::log(static_cast<double>(dimension))));
}

CmaEs::CmaEs(const Eigen::VectorXd& x0, double sigma0, int population, std::uint64_t seed)
    : n_(static_cast<int>(x0.size())), mean_(x0), sigma_(sigma0), rng_(seed) {
  if (n_ < 1) {
    throw std::invalid_argument("CMA-ES: empty start point");
  }
  if (!(sigma0 > 0.0) || !std::isfinite(sigma0)) {
    throw std::invalid_argument("CMA-ES: sigma0 must be positive and finite");
  }
  lambda_ = population > 0 ? population : defaultCmaPopulation(n_);
  if (lambda_ < 2) {
    throw std::invalid_argument("CMA-ES: population must be at least 2");
  }
  const double n = n_;
  // Selection and recombination (tutorial, Table 1).
  mu_ = lambda_ / 2;
  weights_.resize(mu_);
  for (int i = 0; i < mu_; ++i) {
    weights_[i] = std::log((lambda_ + 1.0) / 2.0) - std::log(i + 1.0);
  }
  weights_ /= weights_.sum();
  mueff_ = 1.0 / weights_.squaredNorm();
  // Adaptation (tutorial, Table 1, alpha_mu = 2).
  cc_ = (4.0 + mueff_ / n) / (n + 4.0 + 2.0 * mueff_ / n);
  cs_ = (mueff_ + 2.0) / (n + mueff_ + 5.0);
  c1_ = 2.0 / ((n + 1.3) * (n + 1.3) + mueff_);
  cmu_ =
      std::min(1.0 - c1_, 2.0 * (mueff_ - 2.0 + 1.0 / mueff_) / ((n + 2.0) * (n + 2.0) + mueff_));
  damps_ = 1.0 + 2.0 * std::max(0.0, std::sqrt((mueff_ - 1.0) / (n + 1.0)) - 1.0) + cs_;
  chi_n_ = std::sqrt(n) * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n));
  // The tutorial's Matlab code: eigendecomposition when more than
  // lambda / (c1 + cmu) / n / 10 evaluations have passed, O(n^2) per evaluation.
  lazy_gap_evaluations_ = lambda_ / (c1_ + cmu_) / n / 10.0;

  C_ = Eigen::MatrixXd::Identity(n_, n_);
  B_ = Eigen::MatrixXd::Identity(n_, n_);
  D_ = Eigen::VectorXd::Ones(n_);
  invsqrt_C_ = Eigen::MatrixXd::Identity(n_, n_);
  pc_ = Eigen::VectorXd::Zero(n_);
  ps_ = Eigen::VectorXd::Zero(n_);
  z_.resize(n_, lambda_);
  x_.resize(n_, lambda_);
}

double CmaEs::conditionNumber() const {
  const double dmin = D_.minCoeff();
  return dmin > 0.0 ? (D_.maxCoeff() / dmin) * (D_.maxCoeff() / dmin)
                    : std::numeric_limits<double>::infinity();
}

void CmaEs::updateEigensystem() {
  // The updates keep C symmetric in exact arithmetic; symmetrise so rounding
  // cannot skew the eigenvectors.
  C_ = 0.5 * (C_ + C_.transpose()).eval();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(C_);
  B_ = eig.eigenvectors();
  D_ = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  const Eigen::VectorXd inv_d = D_.unaryExpr([](double d) { return d > 0.0 ? 1.0 / d : 0.0; });
  invsqrt_C_ = B_ * inv_d.asDiagonal() * B_.transpose();
  eigen_evaluations_ = evaluations_;
}

const Eigen::MatrixXd& CmaEs::ask() {
  if (static_cast<double>(evaluations_ - eigen_evaluations_) > lazy_gap_evaluations_) {
    updateEigensystem();
  }
  for (int k = 0; k < lambda_; ++k) {
    for (int i = 0; i < n_; ++i) {
      z_(i, k) = normal_(rng_);
    }
  }
  x_ = (B_ * (D_.asDiagonal() * z_) * sigma_).colwise() + mean_;
  asked_ = true;
  return x_;
}

void CmaEs::tell(const Eigen::VectorXd& f) {
  if (!asked_ || f.size() != lambda_) {
    throw std::invalid_argument("CMA-ES tell: expected one f-value per candidate of the last ask");
  }
  if (f.hasNaN()) {
    throw std::invalid_argument("CMA-ES tell: an f-value is NaN");
  }
  asked_ = false;
  evaluations_ += lambda_;
  ++iteration_;
  std::vector<int> order(static_cast<std::size_t>(lambda_));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return f[a] < f[b]; });

  const double n = n_;
  Eigen::MatrixXd y_sel(n_, mu_);  // (x_i:lambda - m) / sigma of the mu best
  for (int i = 0; i < mu_; ++i) {
    y_sel.col(i) = (x_.col(order[static_cast<std::size_t>(i)]) - mean_) / sigma_;
  }
  const Eigen::VectorXd y_w = y_sel * weights_;
  mean_ += sigma_ * y_w;

  ps_ = (1.0 - cs_) * ps_ + std::sqrt(cs_ * (2.0 - cs_) * mueff_) * (invsqrt_C_ * y_w);
  const double ps_norm = ps_.norm();
  const bool hsig = ps_norm / std::sqrt(1.0 - std::pow(1.0 - cs_, 2.0 * iteration_)) <
                    (1.4 + 2.0 / (n + 1.0)) * chi_n_;
  pc_ = (1.0 - cc_) * pc_ + (hsig ? std::sqrt(cc_ * (2.0 - cc_) * mueff_) : 0.0) * y_w;
  const double delta_hsig = hsig ? 0.0 : cc_ * (2.0 - cc_);
  C_ *= 1.0 + c1_ * delta_hsig - c1_ - cmu_;  // sum of weights is 1
  C_.noalias() += c1_ * pc_ * pc_.transpose();
  C_.noalias() += cmu_ * y_sel * weights_.asDiagonal() * y_sel.transpose();

  sigma_ *= std::exp(std::min(1.0, cs_ / damps_ * (ps_norm / chi_n_ - 1.0)));

  const double best = f[order.front()];
  last_range_f_ = f[order.back()] - best;
  const auto history = static_cast<std::size_t>(10 + std::ceil(30.0 * n / lambda_));
  recent_best_f_.push_back(best);
  if (recent_best_f_.size() > history) {
    recent_best_f_.erase(recent_best_f_.begin());
  }
}

CmaStop CmaEs::checkStop(const CmaEsOptions& options) const {
  if (iteration_ == 0) {
    return CmaStop::kNone;
  }
  if (conditionNumber() > options.max_condition) {
    return CmaStop::kCondition;
  }
  const auto [lo, hi] = std::minmax_element(recent_best_f_.begin(), recent_best_f_.end());
  const auto history = static_cast<std::size_t>(10 + std::ceil(30.0 * n_ / lambda_));
  if (last_range_f_ < options.tol_fun &&
      (recent_best_f_.size() < history || *hi - *lo < options.tol_fun)) {
    return CmaStop::kTolFun;
  }
  if (sigma_ * D_.maxCoeff() < options.tol_x &&
      (sigma_ * pc_).cwiseAbs().maxCoeff() < options.tol_x) {
    return CmaStop::kTolX;
  }
  // A tenth of a standard deviation along one principal axis (cycled by
  // iteration) does not move the mean: the step is below the resolution of x.
  const int axis = iteration_ % n_;
  const Eigen::VectorXd moved = mean_ + 0.1 * sigma_ * D_[axis] * B_.col(axis);
  if ((moved.array() == mean_.array()).all()) {
    return CmaStop::kNoEffect;
  }
  return CmaStop::kNone;
}

namespace {

std::uint64_t restartSeed(std::uint64_t seed, int restart) {
  // splitmix64 step, so restarts draw independent streams from one seed.
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(restart + 1);
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

void checkOptions(const Eigen::VectorXd& x0, const CmaEsOptions& o) {
  if (x0.size() == 0) {
    throw std::invalid_argument("CMA-ES: empty start point");
  }
  if (!x0.allFinite()) {
    throw std::invalid_argument("CMA-ES: start point is not finite");
  }
  const bool bounded = o.lower.size() > 0 || o.upper.size() > 0;
  if (bounded) {
    if (o.lower.size() != x0.size() || o.upper.size() != x0.size()) {
      throw std::invalid_argument("CMA-ES: lower and upper bounds must both have the size of x0");
    }
    if ((o.lower.array() > o.upper.array()).any()) {
      throw std::invalid_argument("CMA-ES: a lower bound is above its upper bound");
    }
    if ((x0.array() < o.lower.array()).any() || (x0.array() > o.upper.array()).any()) {
      throw std::invalid_argument("CMA-ES: x0 is outside the bounds");
    }
  }
  if (o.restarts < 0 || !(o.ipop_factor >= 1.0)) {
    throw std::invalid_argument("CMA-ES: restarts must be >= 0 and ipop_factor >= 1");
  }
}

}  // namespace

CmaEsResult minimizeCmaEs(const CmaObjective& objective, const Eigen::VectorXd& x0,
                          const CmaEsOptions& options, const CmaProgressCallback& progress) {
  checkOptions(x0, options);
  const int n = static_cast<int>(x0.size());
  const bool bounded = options.lower.size() > 0;
  const long budget =
      options.max_evaluations > 0 ? options.max_evaluations : std::max(10000L, 1000L * n * n);
  Eigen::VectorXd width;
  if (bounded) {
    width = (options.upper - options.lower).cwiseMax(1e-300);
  }

  CmaEsResult result;
  result.best_x = x0;
  double population = options.population > 0 ? options.population : defaultCmaPopulation(n);
  for (int restart = 0; restart <= options.restarts; ++restart) {
    CmaEs es(x0, options.sigma0, static_cast<int>(std::lround(population)),
             restart == 0 ? options.seed : restartSeed(options.seed, restart));
    result.restarts_used = restart;
    Eigen::VectorXd f(es.population());
    Eigen::VectorXd repaired(n);
    CmaStop stop = CmaStop::kNone;
    while (stop == CmaStop::kNone) {
      const Eigen::MatrixXd& candidates = es.ask();
      double generation_best = std::numeric_limits<double>::infinity();
      for (int k = 0; k < es.population(); ++k) {
        double penalty = 0.0;
        if (bounded) {
          repaired = candidates.col(k).cwiseMax(options.lower).cwiseMin(options.upper);
          penalty = options.bound_penalty *
                    ((candidates.col(k) - repaired).cwiseQuotient(width)).squaredNorm();
        } else {
          repaired = candidates.col(k);
        }
        const double value = objective(repaired);
        f[k] = std::isnan(value) ? std::numeric_limits<double>::infinity() : value + penalty;
        if (value < result.best_f) {
          result.best_f = value;
          result.best_x = repaired;
          result.evaluations_at_best = result.evaluations + es.population();
        }
        generation_best = std::min(generation_best, value);
      }
      es.tell(f);
      result.evaluations += es.population();
      ++result.iterations;
      if (result.best_f <= options.target_f) {
        stop = CmaStop::kTargetReached;
      } else if (result.evaluations >= budget) {
        stop = CmaStop::kMaxEvaluations;
      } else {
        stop = es.checkStop(options);
      }
      if (progress) {
        const CmaProgress p{restart,       es.iteration(),  result.evaluations, es.population(),
                            result.best_f, generation_best, es.sigma()};
        if (!progress(p) && stop == CmaStop::kNone) {
          stop = CmaStop::kCallback;
        }
      }
    }
    result.reason = stop;
    if (stop == CmaStop::kTargetReached || stop == CmaStop::kMaxEvaluations ||
        stop == CmaStop::kCallback) {
      break;
    }
    if (options.ipop) {
      population *= options.ipop_factor;
    }
  }
  return result;
}

}  // namespace skillsynth::host::learn
