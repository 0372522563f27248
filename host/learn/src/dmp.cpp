#include "skillsynth/host/learn/dmp.hpp"

#include <Eigen/QR>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "skillsynth/host/input_error.hpp"

namespace skillsynth::host::learn {

double dmpPhase(double t_s, double execution_time_s, double final_phase) {
  return std::exp(std::log(final_phase) * t_s / execution_time_s);
}

Eigen::VectorXd DmpBasis::weightedActivations(double z) const {
  Eigen::VectorXd psi = (-(widths.array() * (z - centres.array()).square())).exp();
  const double sum = psi.sum();
  return sum > 0.0 ? Eigen::VectorXd(z * psi / sum) : Eigen::VectorXd::Zero(psi.size());
}

DmpBasis makeDmpBasis(const DmpParameters& p) {
  if (p.weights_per_dimension < 2) {
    throw std::invalid_argument("DMP: at least 2 weights per dimension");
  }
  if (!(p.overlap > 0.0 && p.overlap < 1.0) || !(p.final_phase > 0.0 && p.final_phase < 1.0)) {
    throw std::invalid_argument("DMP: overlap and final phase must lie in (0, 1)");
  }
  const int k = p.weights_per_dimension;
  DmpBasis b;
  b.centres.resize(k);
  b.widths.resize(k);
  // Centres equally spaced in time over the execution, as phase values (the
  // duration cancels: the phase at i tau / (K - 1) is final_phase^(i / (K - 1))).
  for (int i = 0; i < k; ++i) {
    b.centres[i] = dmpPhase(static_cast<double>(i), k - 1.0, p.final_phase);
  }
  for (int i = 0; i + 1 < k; ++i) {
    const double gap = b.centres[i + 1] - b.centres[i];
    b.widths[i] = -std::log(p.overlap) / (gap * gap);
  }
  b.widths[k - 1] = b.widths[k - 2];
  return b;
}

Eigen::VectorXd Dmp::forcing(double z) const {
  return weights * makeDmpBasis(parameters).weightedActivations(z);
}

namespace {

/// np.gradient's convention: central differences inside, one-sided at the ends.
Eigen::MatrixXd gradient(const Eigen::MatrixXd& y, const std::vector<double>& t) {
  const auto n = y.rows();
  Eigen::MatrixXd d(n, y.cols());
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index lo = i == 0 ? 0 : i - 1;
    const Eigen::Index hi = i == n - 1 ? n - 1 : i + 1;
    const double steps = static_cast<double>(hi - lo);
    const double dt = (t[static_cast<std::size_t>(hi)] - t[static_cast<std::size_t>(lo)]) / steps;
    d.row(i) = (y.row(hi) - y.row(lo)) / steps / dt;
  }
  return d;
}

}  // namespace

Dmp imitateDmp(const std::vector<double>& t_s, const Eigen::MatrixXd& y,
               const DmpParameters& parameters, std::vector<std::string> names) {
  const auto n = static_cast<Eigen::Index>(t_s.size());
  if (n < 3 || y.rows() != n || y.cols() < 1) {
    throw std::invalid_argument("DMP imitate: need at least 3 samples and one time per sample");
  }
  for (std::size_t i = 1; i < t_s.size(); ++i) {
    if (!(t_s[i] > t_s[i - 1])) {
      throw std::invalid_argument("DMP imitate: times must increase strictly");
    }
  }
  if (!names.empty() && static_cast<Eigen::Index>(names.size()) != y.cols()) {
    throw std::invalid_argument("DMP imitate: one name per dimension");
  }
  if (parameters.regularization < 0.0) {
    throw std::invalid_argument("DMP imitate: regularization must be >= 0");
  }
  const DmpBasis basis = makeDmpBasis(parameters);
  Dmp dmp;
  dmp.parameters = parameters;
  dmp.names = std::move(names);
  dmp.execution_time_s = t_s.back() - t_s.front();
  dmp.start = y.row(0).transpose();
  dmp.goal = y.row(n - 1).transpose();

  Eigen::MatrixXd yd = gradient(y, t_s);
  if (!parameters.allow_final_velocity) {
    yd.row(n - 1).setZero();  // the reference imitates a movement that ends at rest
  }
  Eigen::MatrixXd ydd = gradient(yd, t_s);
  ydd.row(n - 1).setZero();
  const double tau = dmp.execution_time_s;
  const double a = parameters.alpha_y;
  const double b = parameters.beta_y;
  // Forces the forcing term must produce along the demonstration, and the
  // design matrix of the regression (one row per sample).
  Eigen::MatrixXd forces(n, y.cols());
  Eigen::MatrixXd design(n, parameters.weights_per_dimension);
  for (Eigen::Index i = 0; i < n; ++i) {
    forces.row(i) =
        tau * tau * ydd.row(i) - a * (b * (dmp.goal.transpose() - y.row(i)) - tau * yd.row(i));
    const double z =
        dmpPhase(t_s[static_cast<std::size_t>(i)] - t_s.front(), tau, parameters.final_phase);
    design.row(i) = basis.weightedActivations(z).transpose();
  }
  const Eigen::MatrixXd normal =
      design.transpose() * design +
      parameters.regularization * Eigen::MatrixXd::Identity(parameters.weights_per_dimension,
                                                            parameters.weights_per_dimension);
  dmp.weights =
      (normal.completeOrthogonalDecomposition().pseudoInverse() * design.transpose() * forces)
          .transpose();
  return dmp;
}

DmpRollout rolloutDmp(const Dmp& dmp, const DmpRolloutOptions& options) {
  const int d = dmp.dimensions();
  const Eigen::VectorXd y0 = options.start.size() > 0 ? options.start : dmp.start;
  const Eigen::VectorXd g = options.goal.size() > 0 ? options.goal : dmp.goal;
  if (y0.size() != d || g.size() != d) {
    throw std::invalid_argument("DMP rollout: start and goal need one value per dimension (" +
                                std::to_string(d) + ")");
  }
  const double tau =
      options.execution_time_s > 0.0 ? options.execution_time_s : dmp.execution_time_s;
  const double run = options.run_time_s > 0.0 ? options.run_time_s : tau;
  if (!(options.dt_s > 0.0) || !(tau > 0.0)) {
    throw std::invalid_argument("DMP rollout: dt and execution time must be positive");
  }
  const DmpBasis basis = makeDmpBasis(dmp.parameters);
  const double a = dmp.parameters.alpha_y;
  const double b = dmp.parameters.beta_y;
  const auto acceleration = [&](const Eigen::VectorXd& y, const Eigen::VectorXd& v,
                                const Eigen::VectorXd& f) -> Eigen::VectorXd {
    return (a * (b * (g - y) - tau * v) + f) / (tau * tau);
  };
  const auto forcing_at = [&](double t) -> Eigen::VectorXd {
    return dmp.weights * basis.weightedActivations(dmpPhase(t, tau, dmp.parameters.final_phase));
  };
  // Sample times 0, dt, ... while t <= run (numpy's arange(0, run + dt, dt)).
  const auto steps =
      static_cast<std::size_t>(std::ceil((run + options.dt_s) / options.dt_s - 1e-9));
  DmpRollout r;
  r.t_s.resize(steps);
  r.y.resize(static_cast<Eigen::Index>(steps), d);
  r.yd.resize(static_cast<Eigen::Index>(steps), d);
  Eigen::VectorXd y = y0;
  Eigen::VectorXd v = Eigen::VectorXd::Zero(d);
  r.t_s[0] = 0.0;
  r.y.row(0) = y.transpose();
  r.yd.row(0) = v.transpose();
  const double dt = options.dt_s;
  for (std::size_t k = 1; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const Eigen::VectorXd f0 = forcing_at(t);
    const Eigen::VectorXd f1 = forcing_at(t + 0.5 * dt);
    const Eigen::VectorXd f2 = forcing_at(t + dt);
    const Eigen::VectorXd k0 = acceleration(y, v, f0);
    const Eigen::VectorXd c1 = v + 0.5 * dt * k0;
    const Eigen::VectorXd k1 = acceleration(y + 0.5 * dt * v, c1, f1);
    const Eigen::VectorXd c2 = v + 0.5 * dt * k1;
    const Eigen::VectorXd k2 = acceleration(y + 0.5 * dt * c1, c2, f1);
    const Eigen::VectorXd c3 = v + dt * k2;
    const Eigen::VectorXd k3 = acceleration(y + dt * c2, c3, f2);
    y += dt * (v + dt / 6.0 * (k0 + k1 + k2));
    v += dt / 6.0 * (k0 + 2.0 * k1 + 2.0 * k2 + k3);
    r.t_s[k] = t;
    r.y.row(static_cast<Eigen::Index>(k)) = y.transpose();
    r.yd.row(static_cast<Eigen::Index>(k)) = v.transpose();
  }
  return r;
}

namespace {

std::vector<double> toVector(const Eigen::VectorXd& v) {
  return {v.data(), v.data() + v.size()};
}

Eigen::VectorXd vectorField(const nlohmann::json& j, const char* key, std::size_t size,
                            const std::string& source) {
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != size) {
    throw InputError(
        locate(source, 0,
               std::string(key) + ": expected an array of " + std::to_string(size) + " numbers"));
  }
  Eigen::VectorXd v(static_cast<Eigen::Index>(size));
  for (std::size_t i = 0; i < size; ++i) {
    if (!j[key][i].is_number()) {
      throw InputError(locate(
          source, 0, std::string(key) + ": element " + std::to_string(i) + " is not a number"));
    }
    v[static_cast<Eigen::Index>(i)] = j[key][i].get<double>();
  }
  return v;
}

}  // namespace

std::string dmpToJson(const Dmp& dmp) {
  nlohmann::json j;
  j["format"] = "skillsynth-dmp-1";
  j["formulation"] = "dfki-ric/movement_primitives DMP";
  j["alpha_y"] = dmp.parameters.alpha_y;
  j["beta_y"] = dmp.parameters.beta_y;
  j["final_phase"] = dmp.parameters.final_phase;
  j["weights_per_dimension"] = dmp.parameters.weights_per_dimension;
  j["overlap"] = dmp.parameters.overlap;
  j["regularization"] = dmp.parameters.regularization;
  j["names"] = dmp.names;
  j["execution_time_s"] = dmp.execution_time_s;
  j["start"] = toVector(dmp.start);
  j["goal"] = toVector(dmp.goal);
  j["weights"] = nlohmann::json::array();
  for (Eigen::Index r = 0; r < dmp.weights.rows(); ++r) {
    j["weights"].push_back(toVector(dmp.weights.row(r).transpose()));
  }
  return j.dump(2) + "\n";
}

Dmp dmpFromJson(const std::string& text, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(locate(source, 0, std::string("not JSON: ") + e.what()));
  }
  if (j.value("format", "") != "skillsynth-dmp-1") {
    throw InputError(locate(source, 0, "format: expected \"skillsynth-dmp-1\""));
  }
  Dmp dmp;
  try {
    dmp.parameters.alpha_y = j.at("alpha_y").get<double>();
    dmp.parameters.beta_y = j.at("beta_y").get<double>();
    dmp.parameters.final_phase = j.at("final_phase").get<double>();
    dmp.parameters.weights_per_dimension = j.at("weights_per_dimension").get<int>();
    dmp.parameters.overlap = j.at("overlap").get<double>();
    dmp.parameters.regularization = j.value("regularization", 0.0);
    dmp.names = j.value("names", std::vector<std::string>{});
    dmp.execution_time_s = j.at("execution_time_s").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(locate(source, 0, e.what()));
  }
  if (!j.contains("start") || !j["start"].is_array() || j["start"].empty()) {
    throw InputError(locate(source, 0, "start: expected a non-empty array"));
  }
  const std::size_t d = j["start"].size();
  dmp.start = vectorField(j, "start", d, source);
  dmp.goal = vectorField(j, "goal", d, source);
  if (!j.contains("weights") || !j["weights"].is_array() || j["weights"].size() != d) {
    throw InputError(locate(source, 0, "weights: expected one row per dimension"));
  }
  const auto k = static_cast<std::size_t>(dmp.parameters.weights_per_dimension);
  dmp.weights.resize(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(k));
  for (std::size_t r = 0; r < d; ++r) {
    nlohmann::json row = {{"w", j["weights"][r]}};
    dmp.weights.row(static_cast<Eigen::Index>(r)) = vectorField(row, "w", k, source).transpose();
  }
  if (!(dmp.execution_time_s > 0.0)) {
    throw InputError(locate(source, 0, "execution_time_s: must be positive"));
  }
  if (!dmp.names.empty() && dmp.names.size() != d) {
    throw InputError(locate(source, 0, "names: one per dimension"));
  }
  try {
    (void)makeDmpBasis(dmp.parameters);
  } catch (const std::invalid_argument& e) {
    throw InputError(locate(source, 0, e.what()));
  }
  return dmp;
}

}  // namespace skillsynth::host::learn
