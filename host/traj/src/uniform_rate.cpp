#include "skillsynth/host/traj/uniform_rate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace skillsynth::host::traj {

RateCheck checkUniformRate(const std::vector<double>& t_s, double tolerance) {
  if (t_s.size() < 2) {
    throw std::invalid_argument("a sample rate needs at least two samples");
  }
  RateCheck check;
  check.rate_hz = static_cast<double>(t_s.size() - 1) / (t_s.back() - t_s.front());
  check.period_s = medianInterval(t_s);
  for (std::size_t i = 1; i < t_s.size(); ++i) {
    const double dt = t_s[i] - t_s[i - 1];
    if (std::abs(dt - check.period_s) > tolerance * check.period_s) {
      check.first_irregular = static_cast<Eigen::Index>(i);
      check.interval_s = dt;
      break;
    }
  }
  return check;
}

double medianInterval(const std::vector<double>& t_s) {
  if (t_s.size() < 2) {
    throw std::invalid_argument("an interval needs at least two samples");
  }
  std::vector<double> dt(t_s.size() - 1);
  for (std::size_t i = 1; i < t_s.size(); ++i) {
    dt[i - 1] = t_s[i] - t_s[i - 1];
  }
  const auto mid = dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2);
  std::nth_element(dt.begin(), mid, dt.end());
  return *mid;
}

Eigen::MatrixXd resampleUniform(const std::vector<double>& t_s, const Eigen::MatrixXd& values,
                                double period_s, std::vector<double>& t_out) {
  if (t_s.size() < 2 || static_cast<Eigen::Index>(t_s.size()) != values.rows() ||
      !(period_s > 0.0)) {
    throw std::invalid_argument("resampleUniform: needs two or more samples and a period > 0");
  }
  const double span = t_s.back() - t_s.front();
  // The small slack keeps the last sample when the span is a whole number of
  // periods up to rounding.
  const auto count = static_cast<std::size_t>(std::floor(span / period_s + 1e-9)) + 1;
  t_out.resize(count);
  Eigen::MatrixXd out(static_cast<Eigen::Index>(count), values.cols());
  std::size_t seg = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const double t = t_s.front() + static_cast<double>(k) * period_s;
    t_out[k] = t;
    while (seg + 2 < t_s.size() && t_s[seg + 1] <= t) {
      ++seg;
    }
    const double w = std::clamp((t - t_s[seg]) / (t_s[seg + 1] - t_s[seg]), 0.0, 1.0);
    const auto r0 = static_cast<Eigen::Index>(seg);
    out.row(static_cast<Eigen::Index>(k)) = (1.0 - w) * values.row(r0) + w * values.row(r0 + 1);
  }
  return out;
}

}  // namespace skillsynth::host::traj
