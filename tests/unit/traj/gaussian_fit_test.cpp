#include "skillsynth/host/traj/gaussian_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace skillsynth::host::traj {
namespace {

Eigen::VectorXd sampleTimes(Eigen::Index n, double rate_hz) {
  return Eigen::VectorXd::LinSpaced(n, 0.0, static_cast<double>(n - 1)) / rate_hz;
}

Eigen::MatrixXd randomMatrix(Eigen::Index rows, Eigen::Index cols, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    m.data()[i] = u(gen);
  }
  return m;
}

TEST(GaussianBasis, StudyCentresAndKernelValues) {
  const auto basis = GaussianBasis::uniform(4, 0.1, 2.0);
  ASSERT_EQ(basis.size(), 4);
  EXPECT_DOUBLE_EQ(basis.centers_s[0], 0.5);  // c_k = (k / N) T, k = 1..N
  EXPECT_DOUBLE_EQ(basis.centers_s[3], 2.0);
  Eigen::VectorXd t(2);
  t << 0.5, 0.0;
  const Eigen::MatrixXd k = basis.design(t);
  EXPECT_DOUBLE_EQ(k(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(k(0, 1), std::exp(-0.25 / 0.1));
  EXPECT_DOUBLE_EQ(k(1, 3), std::exp(-4.0 / 0.1));
  EXPECT_THROW((void)GaussianBasis::uniform(0, 0.1, 1.0), std::invalid_argument);
  EXPECT_THROW((void)GaussianBasis::uniform(3, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW((void)GaussianBasis::uniform(3, 0.1, 0.0), std::invalid_argument);
}

// The study's defaults (N = 60, sigma^2 = 0.1 s^2, 30 Hz, T = 7.5 s): the
// kernels overlap (spacing 0.125 s, sigma 0.32 s), K has condition number
// 3.47e6, and a sum of the same Gaussians is reproduced at every sample.
TEST(GaussianFit, ReproducesASumOfTheSameGaussiansAtDefaults) {
  const Eigen::VectorXd t = sampleTimes(226, 30.0);
  const auto basis = GaussianBasis::uniform(60, 0.1, t[t.size() - 1]);
  const Eigen::MatrixXd w0 = randomMatrix(60, 16, 7);
  const Eigen::MatrixXd a = basis.design(t) * w0;
  const GaussianFit fit = fitGaussians(basis, t, a);
  EXPECT_EQ(fit.rank, 60);
  EXPECT_GT(fit.conditionNumber(), 3.4e6);
  EXPECT_LT(fit.conditionNumber(), 3.55e6);
  const double err = (fit.evaluate(t) - a).cwiseAbs().maxCoeff();
  EXPECT_LT(err, 1e-9) << "max |A| " << a.cwiseAbs().maxCoeff();
}

// Far more kernels than the data resolve (N = 200 on 7.5 s): K is
// numerically rank-deficient, the 1e-10 cut-off drops the noise directions,
// and the fit still reproduces the sum at every sample.
TEST(GaussianFit, CutOffKeepsTheFitExactWhenRankDeficient) {
  const Eigen::VectorXd t = sampleTimes(226, 30.0);
  const auto basis = GaussianBasis::uniform(200, 0.1, t[t.size() - 1]);
  const Eigen::MatrixXd w0 = randomMatrix(200, 4, 9);
  const Eigen::MatrixXd a = basis.design(t) * w0;
  const GaussianFit fit = fitGaussians(basis, t, a);
  EXPECT_LT(fit.rank, 200);
  EXPECT_GT(fit.conditionNumber(), 1e10);
  for (Eigen::Index s = 0; s < fit.singular_values.size(); ++s) {
    EXPECT_EQ(s < fit.rank, fit.singular_values[s] >= 1e-10 * fit.singular_values[0]) << s;
  }
  EXPECT_LT((fit.evaluate(t) - a).cwiseAbs().maxCoeff(), 1e-9 * a.cwiseAbs().maxCoeff());
}

// With well-separated kernels K has full rank, and the fit returns the very
// weights the data were made from.
TEST(GaussianFit, RecoversWeightsWhenWellConditioned) {
  const Eigen::VectorXd t = sampleTimes(301, 30.0);
  const auto basis = GaussianBasis::uniform(10, 0.1, 10.0);
  const Eigen::MatrixXd w0 = randomMatrix(10, 3, 11);
  const GaussianFit fit = fitGaussians(basis, t, basis.design(t) * w0);
  EXPECT_EQ(fit.rank, 10);
  EXPECT_LT(fit.conditionNumber(), 1e3);
  EXPECT_LT((fit.weights - w0).cwiseAbs().maxCoeff(), 1e-12);
  // Between the samples too, the analytic form is the original one.
  const Eigen::VectorXd mid = t.head(300).array() + 1.0 / 60.0;
  EXPECT_LT((fit.evaluate(mid) - basis.design(mid) * w0).cwiseAbs().maxCoeff(), 1e-12);
}

// Exactly the pseudo-inverse: the residual is orthogonal to K's range.
TEST(GaussianFit, ResidualIsOrthogonalToTheKernels) {
  const Eigen::VectorXd t = sampleTimes(301, 30.0);
  const auto basis = GaussianBasis::uniform(12, 0.1, 10.0);
  const Eigen::MatrixXd a = randomMatrix(301, 2, 3);
  const GaussianFit fit = fitGaussians(basis, t, a);
  const Eigen::MatrixXd k = basis.design(t);
  EXPECT_LT((k.transpose() * (k * fit.weights - a)).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(GaussianFit, RefusesMismatchedInput) {
  const auto basis = GaussianBasis::uniform(5, 0.1, 1.0);
  EXPECT_THROW((void)fitGaussians(basis, sampleTimes(10, 30.0), Eigen::MatrixXd::Zero(9, 1)),
               std::invalid_argument);
  EXPECT_THROW((void)fitGaussians(basis, Eigen::VectorXd(), Eigen::MatrixXd()),
               std::invalid_argument);
}

}  // namespace
}  // namespace skillsynth::host::traj
