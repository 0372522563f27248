#include "skillsynth/host/learn/test_functions.hpp"

#include <cmath>

namespace skillsynth::host::learn {

double sphereFunction(const Eigen::VectorXd& x) {
  return x.squaredNorm();
}

double ellipsoidFunction(const Eigen::VectorXd& x) {
  const auto n = x.size();
  double f = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double exponent = n > 1 ? 2.0 * static_cast<double>(i) / static_cast<double>(n - 1) : 0.0;
    f += std::pow(1e3, exponent) * x[i] * x[i];
  }
  return f;
}

double rosenbrockFunction(const Eigen::VectorXd& x) {
  double f = 0.0;
  for (Eigen::Index i = 0; i + 1 < x.size(); ++i) {
    const double a = x[i] * x[i] - x[i + 1];
    const double b = x[i] - 1.0;
    f += 100.0 * a * a + b * b;
  }
  return f;
}

}  // namespace skillsynth::host::learn
