#include "skillsynth/host/learn/cartesian_dmp.hpp"

#include <Eigen/QR>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "skillsynth/host/input_error.hpp"

namespace skillsynth::host::learn {

Eigen::Vector3d quaternionDifference(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  Eigen::Quaterniond d = a * b.conjugate();
  if (d.w() < 0.0) {
    d.coeffs() = -d.coeffs();  // the shorter way round: angle in [0, pi]
  }
  const double s = d.vec().norm();
  if (s < 1e-300) {
    return Eigen::Vector3d::Zero();
  }
  return 2.0 * std::atan2(s, d.w()) / s * d.vec();
}

Eigen::Quaterniond quaternionFromRotationVector(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle < 1e-300) {
    return Eigen::Quaterniond::Identity();
  }
  const Eigen::Vector3d axis = v / angle;
  const double s = std::sin(0.5 * angle);
  return {std::cos(0.5 * angle), s * axis.x(), s * axis.y(), s * axis.z()};
}

Eigen::Vector3d CartesianDmp::orientationForcing(double z) const {
  return orientation_weights * makeDmpBasis(parameters).weightedActivations(z);
}

CartesianDmp imitateCartesianDmp(const std::vector<double>& t_s, const Eigen::MatrixXd& positions,
                                 const std::vector<Eigen::Quaterniond>& orientations,
                                 const DmpParameters& parameters) {
  const auto n = static_cast<Eigen::Index>(t_s.size());
  if (positions.cols() != 3 || positions.rows() != n ||
      static_cast<Eigen::Index>(orientations.size()) != n) {
    throw std::invalid_argument(
        "Cartesian DMP imitate: need positions (steps x 3) and one quaternion per time");
  }
  for (std::size_t i = 0; i < orientations.size(); ++i) {
    if (std::abs(orientations[i].norm() - 1.0) > 1e-6) {
      throw std::invalid_argument("Cartesian DMP imitate: quaternion " + std::to_string(i) +
                                  " is not of unit norm");
    }
  }
  CartesianDmp dmp;
  dmp.position = imitateDmp(t_s, positions, parameters, {"x", "y", "z"});  // checks the times
  dmp.parameters = parameters;
  dmp.execution_time_s = dmp.position.execution_time_s;
  dmp.start_orientation = orientations.front();
  dmp.goal_orientation = orientations.back();

  // Angular velocity and acceleration (world frame), np.gradient's stencil.
  Eigen::MatrixXd w(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto lo = static_cast<std::size_t>(i == 0 ? 0 : i - 1);
    const auto hi = static_cast<std::size_t>(i == n - 1 ? n - 1 : i + 1);
    w.row(i) = (quaternionDifference(orientations[hi], orientations[lo]) / (t_s[hi] - t_s[lo]))
                   .transpose();
  }
  if (!parameters.allow_final_velocity) {
    w.row(n - 1).setZero();
  }
  Eigen::MatrixXd wd(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index lo = i == 0 ? 0 : i - 1;
    const Eigen::Index hi = i == n - 1 ? n - 1 : i + 1;
    wd.row(i) = (w.row(hi) - w.row(lo)) /
                (t_s[static_cast<std::size_t>(hi)] - t_s[static_cast<std::size_t>(lo)]);
  }
  wd.row(n - 1).setZero();

  const DmpBasis basis = makeDmpBasis(parameters);
  const double tau = dmp.execution_time_s;
  const double a = parameters.alpha_y;
  const double b = parameters.beta_y;
  Eigen::MatrixXd forces(n, 3);
  Eigen::MatrixXd design(n, parameters.weights_per_dimension);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d to_goal =
        quaternionDifference(dmp.goal_orientation, orientations[static_cast<std::size_t>(i)]);
    forces.row(i) = tau * tau * wd.row(i) - a * (b * to_goal.transpose() - tau * w.row(i));
    const double z =
        dmpPhase(t_s[static_cast<std::size_t>(i)] - t_s.front(), tau, parameters.final_phase);
    design.row(i) = basis.weightedActivations(z).transpose();
  }
  const int k = parameters.weights_per_dimension;
  const Eigen::MatrixXd normal =
      design.transpose() * design + parameters.regularization * Eigen::MatrixXd::Identity(k, k);
  dmp.orientation_weights =
      (normal.completeOrthogonalDecomposition().pseudoInverse() * design.transpose() * forces)
          .transpose();
  return dmp;
}

CartesianDmpRollout rolloutCartesianDmp(const CartesianDmp& dmp,
                                        const CartesianDmpRolloutOptions& options) {
  if (!(options.int_dt_s > 0.0)) {
    throw std::invalid_argument("Cartesian DMP rollout: int_dt must be positive");
  }
  DmpRolloutOptions po;
  po.start = options.start_position;
  po.goal = options.goal_position;
  po.execution_time_s = options.execution_time_s;
  po.run_time_s = options.run_time_s;
  po.dt_s = options.dt_s;
  const DmpRollout p = rolloutDmp(dmp.position, po);  // checks sizes, dt and times

  const double tau =
      options.execution_time_s > 0.0 ? options.execution_time_s : dmp.execution_time_s;
  const Eigen::Quaterniond goal =
      (options.goal_orientation_given ? options.goal_orientation : dmp.goal_orientation)
          .normalized();
  Eigen::Quaterniond q =
      (options.start_orientation_given ? options.start_orientation : dmp.start_orientation)
          .normalized();
  const DmpBasis basis = makeDmpBasis(dmp.parameters);
  const double a = dmp.parameters.alpha_y;
  const double b = dmp.parameters.beta_y;

  CartesianDmpRollout r;
  r.t_s = p.t_s;
  r.positions = p.y;
  const auto steps = static_cast<Eigen::Index>(p.t_s.size());
  r.orientations.reserve(p.t_s.size());
  r.angular_velocity_rad_s.resize(steps, 3);
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();
  r.orientations.push_back(q);
  r.angular_velocity_rad_s.row(0) = omega.transpose();
  for (Eigen::Index k = 1; k < steps; ++k) {
    const double t_end = p.t_s[static_cast<std::size_t>(k)];
    double t = p.t_s[static_cast<std::size_t>(k - 1)];
    while (t < t_end) {
      const double h = std::min(options.int_dt_s, t_end - t);
      t += h;
      const double z = dmpPhase(t, tau, dmp.parameters.final_phase);
      const Eigen::Vector3d f = dmp.orientation_weights * basis.weightedActivations(z);
      const Eigen::Vector3d acc =
          (a * (b * quaternionDifference(goal, q) - tau * omega) + f) / (tau * tau);
      omega += h * acc;
      // Products of unit quaternions drift from norm 1 only by rounding;
      // normalising keeps that drift from accumulating over long rollouts.
      q = (quaternionFromRotationVector(h * omega) * q).normalized();
    }
    r.orientations.push_back(q);
    r.angular_velocity_rad_s.row(k) = omega.transpose();
  }
  return r;
}

namespace {

nlohmann::json quaternionJson(const Eigen::Quaterniond& q) {
  return {q.w(), q.x(), q.y(), q.z()};
}

Eigen::Quaterniond quaternionField(const nlohmann::json& j, const char* key,
                                   const std::string& source) {
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != 4) {
    throw InputError(locate(source, 0, std::string(key) + ": expected [w, x, y, z]"));
  }
  double c[4];
  for (std::size_t i = 0; i < 4; ++i) {
    if (!j[key][i].is_number()) {
      throw InputError(locate(source, 0, std::string(key) + ": expected numbers"));
    }
    c[i] = j[key][i].get<double>();
  }
  Eigen::Quaterniond q(c[0], c[1], c[2], c[3]);  // not const: returned by move
  if (std::abs(q.norm() - 1.0) > 1e-6) {
    throw InputError(locate(source, 0, std::string(key) + ": not a unit quaternion"));
  }
  return q;
}

}  // namespace

std::string cartesianDmpToJson(const CartesianDmp& dmp) {
  nlohmann::json j;
  j["format"] = "skillsynth-cartesian-dmp-1";
  j["formulation"] = "dfki-ric/movement_primitives CartesianDMP";
  j["position"] = nlohmann::json::parse(dmpToJson(dmp.position));
  j["start_orientation_wxyz"] = quaternionJson(dmp.start_orientation);
  j["goal_orientation_wxyz"] = quaternionJson(dmp.goal_orientation);
  j["orientation_weights"] = nlohmann::json::array();
  for (Eigen::Index r = 0; r < dmp.orientation_weights.rows(); ++r) {
    const Eigen::VectorXd row = dmp.orientation_weights.row(r).transpose();
    j["orientation_weights"].push_back(std::vector<double>(row.data(), row.data() + row.size()));
  }
  return j.dump(2) + "\n";
}

CartesianDmp cartesianDmpFromJson(const std::string& text, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(locate(source, 0, std::string("not JSON: ") + e.what()));
  }
  if (j.value("format", "") != "skillsynth-cartesian-dmp-1" || !j.contains("position")) {
    throw InputError(locate(source, 0, "format: expected \"skillsynth-cartesian-dmp-1\""));
  }
  CartesianDmp dmp;
  dmp.position = dmpFromJson(j["position"].dump(), source);
  if (dmp.position.dimensions() != 3) {
    throw InputError(locate(source, 0, "position: expected 3 dimensions (x, y, z)"));
  }
  dmp.parameters = dmp.position.parameters;
  dmp.execution_time_s = dmp.position.execution_time_s;
  dmp.start_orientation = quaternionField(j, "start_orientation_wxyz", source);
  dmp.goal_orientation = quaternionField(j, "goal_orientation_wxyz", source);
  const auto k = static_cast<std::size_t>(dmp.parameters.weights_per_dimension);
  const nlohmann::json& w =
      j.contains("orientation_weights") ? j["orientation_weights"] : nlohmann::json();
  if (!w.is_array() || w.size() != 3) {
    throw InputError(locate(source, 0, "orientation_weights: expected 3 rows"));
  }
  dmp.orientation_weights.resize(3, static_cast<Eigen::Index>(k));
  for (std::size_t r = 0; r < 3; ++r) {
    if (!w[r].is_array() || w[r].size() != k) {
      throw InputError(
          locate(source, 0, "orientation_weights: expected " + std::to_string(k) + " per row"));
    }
    for (std::size_t c = 0; c < k; ++c) {
      if (!w[r][c].is_number()) {
        throw InputError(locate(source, 0, "orientation_weights: expected numbers"));
      }
      dmp.orientation_weights(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
          w[r][c].get<double>();
    }
  }
  return dmp;
}

}  // namespace skillsynth::host::learn
