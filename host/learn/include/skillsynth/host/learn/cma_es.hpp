#pragma once
// CMA-ES, the project's one derivative-free minimiser (embodiment mapping, the
// physics bench's skill search). Strategy parameters are the defaults of
// N. Hansen, "The CMA Evolution Strategy: A Tutorial" (arXiv:1604.00772,
// Table 1): lambda = 4 + floor(3 ln n), mu = floor(lambda / 2), log-weights,
// cumulative step-size adaptation, rank-one and rank-mu covariance updates, and
// an eigendecomposition only every lambda / ((c1 + cmu) n 10) evaluations.
//
// Two interfaces: the ask/tell object (CmaEs) for callers that evaluate
// populations themselves, and minimizeCmaEs(), which adds bounds, restarts
// (optionally IPOP: population doubled each restart) and a progress callback.
// Non-RT host code; one CmaEs per thread.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace skillsynth::host::learn {

/// Why a run (or one restart of it) stopped.
enum class CmaStop {
  kNone,            ///< still running
  kTargetReached,   ///< best f <= target_f
  kMaxEvaluations,  ///< evaluation budget used up (over all restarts)
  kTolFun,          ///< f range of this and recent generations below tol_fun
  kTolX,            ///< sigma * sqrt(largest eigenvalue of C) below tol_x
  kCondition,       ///< cond(C) above max_condition
  kNoEffect,        ///< adding 0.1 sigma along an axis of C leaves the mean unchanged
  kCallback,        ///< the progress callback asked to stop
};

[[nodiscard]] std::string cmaStopName(CmaStop reason);

struct CmaEsOptions {
  double sigma0 = 0.5;  ///< initial step size, in the units of x
  int population = 0;   ///< lambda; 0 = 4 + floor(3 ln n)
  std::uint64_t seed = 1;
  /// Box bounds (both empty = unbounded, else both of size n, lower <= upper).
  /// Candidates outside are evaluated at their projection onto the box plus
  /// bound_penalty * sum(((x - x_box) / (upper - lower))^2) (Hansen's tutorial,
  /// B.3: repair for the evaluation, penalise, update with the unrepaired x).
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
  double bound_penalty = 1e4;
  // Stopping rules (any one stops a restart).
  long max_evaluations = 0;  ///< over all restarts; 0 = 1000 n^2 (at least 10000)
  double target_f = -std::numeric_limits<double>::infinity();
  double tol_fun = 1e-12;
  double tol_x = 1e-11;
  double max_condition = 1e14;
  /// Restarts after a restart stopped by tol_fun, tol_x, condition or no
  /// effect (not by target, budget or callback). Each starts at x0 again
  /// with sigma0 and a new random stream.
  int restarts = 0;
  bool ipop = false;         ///< multiply lambda by ipop_factor at each restart
  double ipop_factor = 2.0;  ///< IPOP-CMA-ES (Auger and Hansen 2005)
};

/// What the progress callback sees once per generation.
struct CmaProgress {
  int restart = 0;  ///< 0 for the first run
  int iteration = 0;
  long evaluations = 0;  ///< over all restarts
  int population = 0;
  double best_f = 0.0;        ///< best over all restarts so far
  double generation_f = 0.0;  ///< best of this generation
  double sigma = 0.0;
};

struct CmaEsResult {
  Eigen::VectorXd best_x;  ///< inside the bounds, when there are bounds
  double best_f = std::numeric_limits<double>::infinity();
  long evaluations = 0;          ///< total used
  long evaluations_at_best = 0;  ///< evaluations counted when best_f was found (whole generations)
  int iterations = 0;            ///< over all restarts
  int restarts_used = 0;
  CmaStop reason = CmaStop::kNone;  ///< why the last restart stopped
};

using CmaObjective = std::function<double(const Eigen::VectorXd& x)>;
/// Return false to stop the run (reason kCallback).
using CmaProgressCallback = std::function<bool(const CmaProgress& progress)>;

/// The ask/tell strategy: one run, no bounds, no restarts.
class CmaEs {
 public:
  /// Throws std::invalid_argument for an empty x0, sigma0 <= 0 or population < 2.
  CmaEs(const Eigen::VectorXd& x0, double sigma0, int population, std::uint64_t seed);

  [[nodiscard]] int dimension() const { return static_cast<int>(mean_.size()); }
  [[nodiscard]] int population() const { return lambda_; }
  [[nodiscard]] int parents() const { return mu_; }
  [[nodiscard]] double muEff() const { return mueff_; }
  [[nodiscard]] const Eigen::VectorXd& weights() const { return weights_; }
  [[nodiscard]] const Eigen::VectorXd& mean() const { return mean_; }
  [[nodiscard]] double sigma() const { return sigma_; }
  [[nodiscard]] const Eigen::MatrixXd& covariance() const { return C_; }
  [[nodiscard]] int iteration() const { return iteration_; }
  [[nodiscard]] long evaluations() const { return evaluations_; }
  /// cond(C) from the latest eigendecomposition.
  [[nodiscard]] double conditionNumber() const;

  /// lambda candidates m + sigma B D z, one per column (n x lambda).
  [[nodiscard]] const Eigen::MatrixXd& ask();
  /// Updates the distribution from the f-values of the columns of the last
  /// ask() (smaller is better). Throws std::invalid_argument on a size mismatch
  /// or a NaN value.
  void tell(const Eigen::VectorXd& f);

  /// The stopping rules on the current state (not target or budget).
  [[nodiscard]] CmaStop checkStop(const CmaEsOptions& options) const;

 private:
  void updateEigensystem();

  int n_ = 0;
  int lambda_ = 0;
  int mu_ = 0;
  Eigen::VectorXd weights_;  // mu positive weights, sum 1
  double mueff_ = 0.0;
  double cc_ = 0.0;
  double cs_ = 0.0;
  double c1_ = 0.0;
  double cmu_ = 0.0;
  double damps_ = 0.0;
  double chi_n_ = 0.0;  // E||N(0, I)||
  double lazy_gap_evaluations_ = 0.0;

  Eigen::VectorXd mean_;
  double sigma_ = 0.0;
  Eigen::MatrixXd C_;
  Eigen::MatrixXd B_;  // eigenvectors of C
  Eigen::VectorXd D_;  // sqrt of the eigenvalues
  Eigen::MatrixXd invsqrt_C_;
  Eigen::VectorXd pc_;
  Eigen::VectorXd ps_;
  long eigen_evaluations_ = 0;

  Eigen::MatrixXd z_;  // n x lambda standard normal draws of the last ask
  Eigen::MatrixXd x_;  // n x lambda candidates of the last ask
  bool asked_ = false;
  int iteration_ = 0;
  long evaluations_ = 0;
  std::vector<double> recent_best_f_;  // best f of recent generations, for tol_fun
  double last_range_f_ = std::numeric_limits<double>::infinity();

  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

/// Minimises `objective` from x0 with bounds, stopping rules and restarts.
/// Throws std::invalid_argument for inconsistent options (bounds of the wrong
/// size or crossed, x0 outside the bounds, sigma0 <= 0).
[[nodiscard]] CmaEsResult minimizeCmaEs(const CmaObjective& objective, const Eigen::VectorXd& x0,
                                        const CmaEsOptions& options,
                                        const CmaProgressCallback& progress = {});

/// The default population 4 + floor(3 ln n).
[[nodiscard]] int defaultCmaPopulation(int dimension);

}  // namespace skillsynth::host::learn
