// CMA-ES: strategy parameters as in Hansen's tutorial, convergence, seeds,
// bounds, restarts and the callback. Evaluation counts, not times.

#include "skillsynth/host/learn/cma_es.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "skillsynth/host/learn/test_functions.hpp"

namespace skillsynth::host::learn {
namespace {

TEST(CmaEsParameters, TutorialDefaultsForTenDimensions) {
  const CmaEs es(Eigen::VectorXd::Zero(10), 0.5, 0, 1);
  EXPECT_EQ(es.population(), 10);  // 4 + floor(3 ln 10) = 4 + 6
  EXPECT_EQ(es.parents(), 5);
  // w_i proportional to ln(5.5) - ln(i), i = 1..5, normalised.
  std::vector<double> w;
  double sum = 0.0;
  for (int i = 1; i <= 5; ++i) {
    w.push_back(std::log(5.5) - std::log(i));
    sum += w.back();
  }
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(es.weights()[i], w[static_cast<std::size_t>(i)] / sum, 1e-15);
  }
  EXPECT_NEAR(es.muEff(), 3.1672992, 1e-6);
  EXPECT_EQ(defaultCmaPopulation(2), 6);
  EXPECT_EQ(defaultCmaPopulation(100), 17);
}

TEST(CmaEs, ConvergesOnSphereEllipsoidAndRosenbrock) {
  CmaEsOptions o;
  o.target_f = 1e-8;
  o.seed = 3;
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(10, 0.5);
  const auto s = minimizeCmaEs(sphereFunction, x0, o);
  EXPECT_EQ(s.reason, CmaStop::kTargetReached);
  EXPECT_LE(s.best_f, 1e-8);
  EXPECT_LT(s.evaluations_at_best, 2000);  // purecma's median is 1370
  EXPECT_LT(s.best_x.norm(), 1e-3);
  const auto e = minimizeCmaEs(ellipsoidFunction, x0, o);
  EXPECT_LE(e.best_f, 1e-8);
  EXPECT_LT(e.evaluations_at_best, 8000);
  const auto r = minimizeCmaEs(rosenbrockFunction, x0, o);
  EXPECT_LE(r.best_f, 1e-8);
  EXPECT_LT((r.best_x - Eigen::VectorXd::Ones(10)).norm(), 1e-3);
}

TEST(CmaEs, SameSeedSameRunOtherSeedOtherRun) {
  CmaEsOptions o;
  o.target_f = 1e-8;
  o.seed = 7;
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(6, 0.5);
  const auto a = minimizeCmaEs(rosenbrockFunction, x0, o);
  const auto b = minimizeCmaEs(rosenbrockFunction, x0, o);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.best_f, b.best_f);
  EXPECT_EQ(a.best_x, b.best_x);
  o.seed = 8;
  const auto c = minimizeCmaEs(rosenbrockFunction, x0, o);
  EXPECT_NE(a.best_x, c.best_x);
}

TEST(CmaEs, BoundsHoldTheBestPointInsideAndFindTheBoundaryMinimum) {
  // Minimum of the unconstrained sphere around (2, 2, 2) lies outside [-1, 1]^3:
  // the constrained minimum is the corner (1, 1, 1).
  CmaEsOptions o;
  o.lower = Eigen::VectorXd::Constant(3, -1.0);
  o.upper = Eigen::VectorXd::Constant(3, 1.0);
  o.max_evaluations = 3000;
  int outside = 0;
  const auto f = [&](const Eigen::VectorXd& x) {
    outside += ((x.array() < -1.0) || (x.array() > 1.0)).any() ? 1 : 0;
    return (x - Eigen::Vector3d::Constant(2.0)).squaredNorm();
  };
  const auto r = minimizeCmaEs(f, Eigen::VectorXd::Zero(3), o);
  EXPECT_EQ(outside, 0);  // the objective only ever sees repaired points
  EXPECT_NEAR(r.best_x[0], 1.0, 1e-6);
  EXPECT_NEAR(r.best_x[1], 1.0, 1e-6);
  EXPECT_NEAR(r.best_x[2], 1.0, 1e-6);
  EXPECT_NEAR(r.best_f, 3.0, 1e-5);
}

TEST(CmaEs, IpopRestartsDoubleThePopulation) {
  // A flat objective stops every restart by tol_fun at once.
  CmaEsOptions o;
  o.restarts = 3;
  o.ipop = true;
  std::vector<int> populations;
  const auto r =
      minimizeCmaEs([](const Eigen::VectorXd&) { return 1.0; }, Eigen::VectorXd::Zero(4), o,
                    [&](const CmaProgress& p) {
                      if (p.iteration == 1) {
                        populations.push_back(p.population);
                      }
                      return true;
                    });
  EXPECT_EQ(r.reason, CmaStop::kTolFun);
  EXPECT_EQ(r.restarts_used, 3);
  EXPECT_EQ(populations, (std::vector<int>{8, 16, 32, 64}));
  EXPECT_EQ(r.evaluations, 8 + 16 + 32 + 64);
}

TEST(CmaEs, IpopRestartsEscapeRastriginLocalMinima) {
  // 4-D Rastrigin: one run with lambda = 8 usually ends in a local minimum;
  // IPOP restarts reach the global one.
  const auto rastrigin = [](const Eigen::VectorXd& x) {
    double f = 10.0 * static_cast<double>(x.size());
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      f += x[i] * x[i] - 10.0 * std::cos(2.0 * M_PI * x[i]);
    }
    return f;
  };
  CmaEsOptions o;
  o.sigma0 = 2.0;
  o.target_f = 1e-6;
  o.tol_fun = 1e-9;
  o.restarts = 9;
  o.ipop = true;
  o.max_evaluations = 200000;
  o.seed = 5;
  const auto r = minimizeCmaEs(rastrigin, Eigen::VectorXd::Constant(4, 3.0), o);
  EXPECT_EQ(r.reason, CmaStop::kTargetReached);
  EXPECT_GE(r.restarts_used, 1);
  EXPECT_LE(r.best_f, 1e-6);
}

TEST(CmaEs, CallbackStopsAndBudgetStops) {
  CmaEsOptions o;
  int calls = 0;
  const auto r = minimizeCmaEs(sphereFunction, Eigen::VectorXd::Constant(5, 1.0), o,
                               [&](const CmaProgress&) { return ++calls < 4; });
  EXPECT_EQ(r.reason, CmaStop::kCallback);
  EXPECT_EQ(r.iterations, 4);
  o.max_evaluations = 100;
  const auto b = minimizeCmaEs(rosenbrockFunction, Eigen::VectorXd::Constant(5, 0.0), o);
  EXPECT_EQ(b.reason, CmaStop::kMaxEvaluations);
  EXPECT_GE(b.evaluations, 100);
  EXPECT_LT(b.evaluations, 100 + 8);
}

TEST(CmaEs, RejectsBadOptions) {
  CmaEsOptions o;
  o.lower = Eigen::VectorXd::Zero(2);
  o.upper = Eigen::VectorXd::Ones(3);
  EXPECT_THROW((void)minimizeCmaEs(sphereFunction, Eigen::VectorXd::Zero(2), o),
               std::invalid_argument);
  o.upper = Eigen::VectorXd::Ones(2);
  EXPECT_THROW((void)minimizeCmaEs(sphereFunction, Eigen::VectorXd::Constant(2, 2.0), o),
               std::invalid_argument);
  EXPECT_THROW(CmaEs(Eigen::VectorXd::Zero(2), 0.0, 0, 1), std::invalid_argument);
  CmaEs es(Eigen::VectorXd::Zero(2), 1.0, 0, 1);
  EXPECT_THROW(es.tell(Eigen::VectorXd::Zero(6)), std::invalid_argument);  // no ask yet
}

}  // namespace
}  // namespace skillsynth::host::learn
