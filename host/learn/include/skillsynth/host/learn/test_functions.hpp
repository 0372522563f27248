#pragma once
// The classic test objectives of CMA-ES papers, as defined in Hansen's purecma
// (cma/purecma.py, class ff), so evaluation counts compare one to one. Used by
// the unit tests and the benchmark driver. Any thread.

#include <Eigen/Core>

namespace skillsynth::host::learn {

/// sum x_i^2.
[[nodiscard]] double sphereFunction(const Eigen::VectorXd& x);

/// sum 1e6^(i / (n - 1)) x_i^2: condition number 1e6 (purecma's elli, aratio 1e3).
[[nodiscard]] double ellipsoidFunction(const Eigen::VectorXd& x);

/// sum 100 (x_i^2 - x_{i+1})^2 + (x_i - 1)^2, minimum 0 at x = 1. n >= 2.
[[nodiscard]] double rosenbrockFunction(const Eigen::VectorXd& x);

}  // namespace skillsynth::host::learn
