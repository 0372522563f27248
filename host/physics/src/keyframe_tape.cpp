#include "skillsynth/host/physics/keyframe_tape.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "skillsynth/host/input_error.hpp"

namespace skillsynth::host::physics {
namespace {

constexpr std::array<const char*, 4> kFingers{"index", "middle", "ring", "little"};
constexpr double kLimitMarginRad = 0.05;

// Periodic Catmull-Rom through (t_k, v_k), k = 0..K-1, period T, at time t.
double periodicSpline(const std::array<double, kKeyframes>& t,
                      const std::array<double, kKeyframes>& v, double period, double time) {
  const double tt = std::fmod(std::fmod(time, period) + period, period);
  int k = kKeyframes - 1;
  for (int i = 0; i + 1 < kKeyframes; ++i) {
    if (tt < t[static_cast<std::size_t>(i) + 1]) {
      k = i;
      break;
    }
  }
  const auto at = [&](int i) {
    const int n = kKeyframes;
    const int w = ((i % n) + n) % n;
    const double shift = std::floor(static_cast<double>(i) / n) * period;
    return std::pair<double, double>{t[static_cast<std::size_t>(w)] + shift,
                                     v[static_cast<std::size_t>(w)]};
  };
  const auto [t0, p0] = at(k - 1);
  const auto [t1, p1] = at(k);
  const auto [t2, p2] = at(k + 1);
  const auto [t3, p3] = at(k + 2);
  double local = tt;
  if (local < t1) {
    local += period;
  }
  const double h = t2 - t1;
  const double s = (local - t1) / h;
  // Tangents of a non-uniform Catmull-Rom (finite differences over the neighbours).
  const double m1 = (p2 - p0) / (t2 - t0) * h;
  const double m2 = (p3 - p1) / (t3 - t1) * h;
  const double s2 = s * s;
  const double s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * p1 + (s3 - 2 * s2 + s) * m1 + (-2 * s3 + 3 * s2) * p2 +
         (s3 - s2) * m2;
}

}  // namespace

std::vector<std::string> fingerActuatorOrder() {
  std::vector<std::string> out;
  for (const char* f : kFingers) {
    for (const char* j : {"_abd", "_prox", "_mid"}) {
      out.push_back(std::string(f) + j);
    }
  }
  return out;
}

void keyframeBounds(const hal::RobotConfig& robot, Eigen::VectorXd& lower, Eigen::VectorXd& upper) {
  const int n = KeyframeLayout::dimension();
  lower.resize(n);
  upper.resize(n);
  for (int k = 1; k < kKeyframes; ++k) {
    lower[KeyframeLayout::timing(k)] = -kMaxTimingShift;
    upper[KeyframeLayout::timing(k)] = kMaxTimingShift;
  }
  const std::vector<std::string> names = fingerActuatorOrder();
  for (int a = 0; a < kFingerActuators; ++a) {
    const auto it = std::find_if(
        robot.actuators.begin(), robot.actuators.end(),
        [&](const hal::ActuatorConfig& c) { return c.name == names[static_cast<std::size_t>(a)]; });
    if (it == robot.actuators.end()) {
      throw std::invalid_argument(robot.source_file + ": no actuator '" +
                                  names[static_cast<std::size_t>(a)] + "'");
    }
    for (int k = 0; k < kKeyframes; ++k) {
      // The kick rides on top: keep room for it below the upper limit.
      const bool proximal = a % 3 == 1;
      lower[KeyframeLayout::angle(k, a)] = it->limits.position_min_rad + kLimitMarginRad;
      upper[KeyframeLayout::angle(k, a)] =
          it->limits.position_max_rad - kLimitMarginRad - (proximal ? kMaxKickRad : 0.0);
    }
  }
  for (int j = 0; j < kKicks; ++j) {
    lower[KeyframeLayout::kickAmplitude(j)] = -kMaxKickRad;
    upper[KeyframeLayout::kickAmplitude(j)] = kMaxKickRad;
    lower[KeyframeLayout::kickInstant(j)] = 0.0;
    upper[KeyframeLayout::kickInstant(j)] = 0.999;
  }
}

Eigen::VectorXd initialKeyframes() {
  // A "tray" gait found by hand on the bench: the fingers nearly straight
  // with the middle joints curled into a lip hold the balls on them; raising
  // a pair of fingers tips its ball back onto the palm, abduction steers it.
  //   k0: all fingers low (prox 0.15)
  //   k1: index + middle raised and turned to the index side
  //   k2: ring + little turned to the index side as well
  //   k3: index + middle low again, ring + little raised
  Eigen::VectorXd x = Eigen::VectorXd::Zero(KeyframeLayout::dimension());
  constexpr double kLow = 0.15;
  constexpr double kHigh = 0.9;
  constexpr double kLip = 0.9;
  constexpr double kTurn = 0.3;
  // prox and abd of (index, middle) and (ring, little) per keyframe
  constexpr double kIndexProx[kKeyframes] = {kLow, kHigh, kHigh, kLow};
  constexpr double kIndexAbd[kKeyframes] = {0.0, kTurn, kTurn, 0.0};
  constexpr double kLittleProx[kKeyframes] = {kLow, kLow, kLow, kHigh};
  constexpr double kLittleAbd[kKeyframes] = {0.0, 0.0, kTurn, kTurn};
  for (int k = 0; k < kKeyframes; ++k) {
    for (int f = 0; f < 4; ++f) {
      const bool index_side = f < 2;
      x[KeyframeLayout::angle(k, 3 * f)] = index_side ? kIndexAbd[k] : kLittleAbd[k];
      x[KeyframeLayout::angle(k, 3 * f + 1)] = index_side ? kIndexProx[k] : kLittleProx[k];
      x[KeyframeLayout::angle(k, 3 * f + 2)] = kLip;
    }
  }
  for (int j = 0; j < kKicks; ++j) {
    x[KeyframeLayout::kickAmplitude(j)] = 0.1;
    x[KeyframeLayout::kickInstant(j)] = (j + 0.5) / kKicks;
  }
  return x;
}

Recording keyframeTape(const Eigen::VectorXd& x, double period_s, const hal::RobotConfig& robot,
                       const std::string& comment) {
  if (x.size() != KeyframeLayout::dimension()) {
    throw std::invalid_argument("keyframeTape: expected " +
                                std::to_string(KeyframeLayout::dimension()) + " parameters, got " +
                                std::to_string(x.size()));
  }
  const auto samples = static_cast<Eigen::Index>(std::llround(period_s * kTapeRateHz));
  std::array<double, kKeyframes> times{};
  const double spacing = period_s / kKeyframes;
  for (int k = 0; k < kKeyframes; ++k) {
    const double shift =
        k == 0 ? 0.0 : std::clamp(x[KeyframeLayout::timing(k)], -kMaxTimingShift, kMaxTimingShift);
    times[static_cast<std::size_t>(k)] = (k + shift) * spacing;
  }
  Recording rec;
  rec.comments.push_back(comment);
  rec.comments.push_back("keyframe tape: " + std::to_string(kKeyframes) + " keyframes, " +
                         std::to_string(kKicks) + " kicks, period " + std::to_string(period_s) +
                         " s, " + std::to_string(static_cast<int>(kTapeRateHz)) +
                         " Hz; thumb held at 0");
  std::ostringstream params;
  params.precision(17);
  params << kParamsComment;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    params << (i > 0 ? "," : "") << x[i];
  }
  rec.comments.push_back(params.str());
  for (const hal::ActuatorConfig& a : robot.actuators) {
    rec.columns.push_back(columnName(a.name, AngleUnit::kDeg));
  }
  rec.values = Eigen::MatrixXd::Zero(samples, static_cast<Eigen::Index>(robot.actuators.size()));
  const std::vector<std::string> names = fingerActuatorOrder();
  for (Eigen::Index m = 0; m < samples; ++m) {
    rec.t_s.push_back(static_cast<double>(m) / kTapeRateHz);
  }
  for (int a = 0; a < kFingerActuators; ++a) {
    const auto it = std::find_if(
        robot.actuators.begin(), robot.actuators.end(),
        [&](const hal::ActuatorConfig& c) { return c.name == names[static_cast<std::size_t>(a)]; });
    if (it == robot.actuators.end()) {
      throw std::invalid_argument(robot.source_file + ": no actuator '" +
                                  names[static_cast<std::size_t>(a)] + "'");
    }
    const auto column = static_cast<Eigen::Index>(it - robot.actuators.begin());
    std::array<double, kKeyframes> values{};
    for (int k = 0; k < kKeyframes; ++k) {
      values[static_cast<std::size_t>(k)] = x[KeyframeLayout::angle(k, a)];
    }
    for (Eigen::Index m = 0; m < samples; ++m) {
      double q = periodicSpline(times, values, period_s, rec.t_s[static_cast<std::size_t>(m)]);
      if (a % 3 == 1) {
        const int j = a / 3;
        const double amplitude =
            std::clamp(x[KeyframeLayout::kickAmplitude(j)], -kMaxKickRad, kMaxKickRad);
        const auto start = static_cast<Eigen::Index>(
            std::floor(std::clamp(x[KeyframeLayout::kickInstant(j)], 0.0, 0.999) *
                       static_cast<double>(samples)));
        // Samples since the kick's rise, the loop wrapping.
        const Eigen::Index since = ((m - start) % samples + samples) % samples;
        const double return_samples = kKickReturnS * kTapeRateHz;
        if (static_cast<double>(since) < return_samples) {
          q += amplitude * (1.0 - static_cast<double>(since) / return_samples);
        }
      }
      q = std::clamp(q, it->limits.position_min_rad, it->limits.position_max_rad);
      rec.values(m, column) = q * 180.0 / std::numbers::pi;
    }
  }
  return rec;
}

Eigen::VectorXd keyframeParams(const Recording& tape, const std::string& name) {
  const std::string prefix = kParamsComment;
  for (const std::string& c : tape.comments) {
    if (c.rfind(prefix, 0) != 0) {
      continue;
    }
    std::vector<double> values;
    std::stringstream in(c.substr(prefix.size()));
    std::string field;
    while (std::getline(in, field, ',')) {
      try {
        std::size_t used = 0;
        values.push_back(std::stod(field, &used));
        if (used != field.size()) {
          throw std::invalid_argument(field);
        }
      } catch (const std::exception&) {
        throw InputError(locate(name, 0, "swap-search params: '" + field + "' is not a number"));
      }
    }
    if (static_cast<int>(values.size()) != KeyframeLayout::dimension()) {
      throw InputError(locate(name, 0,
                              "swap-search params: " + std::to_string(values.size()) +
                                  " values, a keyframe tape has " +
                                  std::to_string(KeyframeLayout::dimension())));
    }
    return Eigen::Map<const Eigen::VectorXd>(values.data(),
                                             static_cast<Eigen::Index>(values.size()));
  }
  throw InputError(locate(name, 0, "no '# swap-search params:' line: not a keyframe tape"));
}

}  // namespace skillsynth::host::physics
