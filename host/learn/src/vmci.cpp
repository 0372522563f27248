#include "skillsynth/host/learn/vmci.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/learn/mt_uniform.hpp"

namespace skillsynth::host::learn {
namespace {

constexpr double kMinusInf = -std::numeric_limits<double>::infinity();

struct Particle {
  int position = 0;  ///< j: the change point this particle starts at
  int centre = 1;    ///< the bell's centre index, 1..kVmciBellCentres
  double map = 0.0;  ///< ln P^MAP of a change point at j (normalised with the filter)
  double a_post = kMinusInf;
  SegmentStatistics ar;  ///< the positions' AR(1) statistics over j..t-1
};

/// Diagonal of the sample covariance (ddof 1) of the first differences of
/// each column: the reference's diag(diag(cov(diff(data)))).
Eigen::MatrixXd differenceVariances(const Eigen::MatrixXd& data) {
  const Eigen::Index n = data.rows();
  const Eigen::MatrixXd diff = data.bottomRows(n - 1) - data.topRows(n - 1);
  const Eigen::MatrixXd centred = diff.rowwise() - diff.colwise().mean();
  const Eigen::VectorXd var = centred.colwise().squaredNorm() / static_cast<double>(n - 2);
  return var.asDiagonal();
}

}  // namespace

Eigen::MatrixXd bellDesign(const std::vector<double>& t_s, int first, int last, int centre) {
  const double start = t_s[static_cast<std::size_t>(first)];
  const double end = t_s[static_cast<std::size_t>(last)];
  const double spacing = (end - start) / (1.0 * kVmciBellCentres + 1);
  const double c = start + centre * spacing;
  const double middle = start + (end - start) / 2.0;
  double r = (end - middle) / 2.0;
  if (r == 0.0) {
    r = 1.0;  // a one-sample segment (the reference's guard)
  }
  Eigen::MatrixXd h(last - first + 1, 2);
  for (int i = first; i <= last; ++i) {
    const double dx = c - t_s[static_cast<std::size_t>(i)];
    h(i - first, 0) = std::exp(-(dx * dx) / (r * r));
    h(i - first, 1) = 1.0;
  }
  return h;
}

double bellLogEvidence(const RegressionPrior& prior, const std::vector<double>& t_s,
                       const Eigen::VectorXd& speed, int first, int last, int centre) {
  // The sums of bellDesign's rows without forming H (this runs for every
  // particle at every sample).
  const double start = t_s[static_cast<std::size_t>(first)];
  const double end = t_s[static_cast<std::size_t>(last)];
  const double c = start + centre * ((end - start) / (1.0 * kVmciBellCentres + 1));
  const double middle = start + (end - start) / 2.0;
  double r = (end - middle) / 2.0;
  if (r == 0.0) {
    r = 1.0;
  }
  double hh = 0.0;
  double h1 = 0.0;
  double hy = 0.0;
  double y1 = 0.0;
  double yy = 0.0;
  for (int i = first; i <= last; ++i) {
    const double dx = c - t_s[static_cast<std::size_t>(i)];
    const double h = std::exp(-(dx * dx) / (r * r));
    const double y = speed(i);
    hh += h * h;
    h1 += h;
    hy += h * y;
    y1 += y;
    yy += y * y;
  }
  SegmentStatistics s;
  s.hh.resize(2, 2);
  s.hh << hh, h1, h1, static_cast<double>(last - first + 1);
  s.hy.resize(2, 1);
  s.hy << hy, y1;
  s.yy = Eigen::MatrixXd::Constant(1, 1, yy);
  s.samples = last - first + 1;
  const SegmentFit fit = fitSegment(prior, s);
  return fit.weights(0, 0) < 0.0 ? kMinusInf : fit.log_evidence;
}

VmciResult segmentVmci(const Eigen::MatrixXd& position, const Eigen::VectorXd& speed,
                       const std::vector<double>& t_s, const VmciOptions& o) {
  const auto n = static_cast<int>(position.rows());
  if (speed.size() != n || static_cast<int>(t_s.size()) != n) {
    throw InputError("vMCI: positions, speed and times differ in length");
  }
  if (n < 3) {
    throw InputError("vMCI: at least 3 samples are needed, got " + std::to_string(n));
  }
  const Eigen::Index d = position.cols();

  // Priors from the data (the reference's VMCI._determine_parameters).
  Eigen::MatrixXd gamma = differenceVariances(position);
  if (gamma.determinant() == 0.0) {
    gamma += kVmciGammaJitter * Eigen::MatrixXd::Identity(d, d);  // else ln 0 later
  }
  const RegressionPrior ar_prior = RegressionPrior::make(
      static_cast<double>(d + kVmciNuExtra), gamma, Eigen::VectorXd::Constant(d, kVmciArWeightStd));
  const double peak = speed.maxCoeff();
  if (!(peak > 0.0)) {
    throw InputError("vMCI: the speed is zero throughout");
  }
  const RegressionPrior bell_prior =
      RegressionPrior::make(1.0 + kVmciNuExtra, differenceVariances(speed),
                            Eigen::VectorXd::Constant(2, std::sqrt(peak / 2.0)));
  const double p = 1.0 / n;  // geometric segment-length prior
  const double log_model_prior = std::log(1.0 / kVmciBellCentres);
  const auto g = [p](int l) { return p * std::pow(1.0 - p, l - 1); };
  const auto big_g = [p](int l) { return 1.0 - std::pow(1.0 - p, l); };

  MtUniform uniform(o.seed);
  VmciResult result;
  std::vector<Particle> particles;
  std::vector<Particle> kept;
  // best_start[t]: the start of the best particle at t (the Viterbi path).
  std::vector<int> best_start(static_cast<std::size_t>(n), 0);
  // AR(1) evidence per start within one step (equal for the 3 bell models).
  std::vector<int> ar_stamp(static_cast<std::size_t>(n), -1);
  std::vector<double> ar_evidence(static_cast<std::size_t>(n), 0.0);
  double map = log_model_prior;
  for (int t = 0; t < n; ++t) {
    if (t > 0) {
      const int i = t - 1;  // the sample every particle takes in now
      const Eigen::VectorXd h = position.row(i > 0 ? i - 1 : 0).transpose();
      const Eigen::VectorXd y = position.row(i).transpose();
      for (Particle& pt : particles) {
        pt.ar.add(h, y);
        const int j = pt.position;
        auto& stamp = ar_stamp[static_cast<std::size_t>(j)];
        if (stamp != t) {
          stamp = t;
          ar_evidence[static_cast<std::size_t>(j)] = fitSegment(ar_prior, pt.ar).log_evidence;
        }
        const double fit = ar_evidence[static_cast<std::size_t>(j)] +
                           bellLogEvidence(bell_prior, t_s, speed, j, i, pt.centre);
        // The reference's expression, in its order: P(j, t, q) with the
        // survivor term, then the length's mass over the survivor term.
        const int l = t - j;
        const double survive = std::log(1.0 - big_g(l - 1));
        const double p_tjq = survive + fit + log_model_prior + pt.map;
        pt.a_post = (p_tjq + std::log(g(l))) - survive;
        if (std::isnan(pt.a_post)) {
          pt.a_post = kMinusInf;
        }
      }
      if (static_cast<int>(particles.size()) > o.max_particles) {
        // Stratified rejection control, normalising in logs first.
        double top = kMinusInf;
        for (const Particle& pt : particles) {
          top = std::max(top, pt.a_post);
        }
        if (top == kMinusInf) {
          throw std::runtime_error("vMCI: every particle has probability 0 at sample " +
                                   std::to_string(t));
        }
        double sum = 0.0;
        for (const Particle& pt : particles) {
          sum += std::exp(pt.a_post - top);
        }
        const double log_norm = std::log(sum) + top;
        const double alpha = o.rejection_threshold;
        kept.clear();
        std::vector<std::size_t> rest;
        std::vector<double> weight(particles.size());
        for (std::size_t k = 0; k < particles.size(); ++k) {
          Particle& pt = particles[k];
          weight[k] = std::exp(pt.a_post - top) / sum;
          pt.map -= log_norm;
          if (weight[k] >= alpha) {
            pt.a_post = std::log(weight[k]);
            kept.push_back(pt);
          } else {
            rest.push_back(k);
          }
        }
        double u = alpha * uniform.next();
        for (const std::size_t k : rest) {
          u -= weight[k];
          if (u <= 0.0) {
            particles[k].a_post = std::log(alpha);
            kept.push_back(particles[k]);
            u += alpha;
          }
        }
        particles.swap(kept);
        ++result.filter_runs;
      }
      result.most_particles = std::max(result.most_particles, static_cast<int>(particles.size()));
      const Particle* best = &particles.front();
      for (const Particle& pt : particles) {
        if (pt.a_post > best->a_post) {
          best = &pt;
        }
      }
      best_start[static_cast<std::size_t>(t)] = best->position;
      map = best->a_post;
    }
    for (int c = 1; c <= kVmciBellCentres; ++c) {
      Particle pt;
      pt.position = t;
      pt.centre = c;
      pt.map = map;
      pt.ar = SegmentStatistics::zero(d, d);
      particles.push_back(std::move(pt));
    }
    if (o.progress) {
      o.progress(t + 1, n);
    }
  }

  // Back along the Viterbi path from the last sample; a border one sample
  // after another replaces it (the reference merges one-sample segments).
  std::vector<int> path{n - 1};
  for (int j = best_start[static_cast<std::size_t>(n - 1)];;
       j = best_start[static_cast<std::size_t>(j)]) {
    path.push_back(j);
    if (j == 0) {
      break;
    }
  }
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    if (!result.change_points.empty() && result.change_points.back() == *it - 1) {
      result.change_points.back() = *it;
    } else {
      result.change_points.push_back(*it);
    }
  }
  return result;
}

}  // namespace skillsynth::host::learn
