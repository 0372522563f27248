#include "skillsynth/host/kinematics/ur_ik.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace skillsynth::host::kinematics {
namespace {

constexpr double kPi = 3.141592653589793;

/// Wraps to (-pi, pi]. The angles here lie within a few turns, so two
/// conditional steps replace std::remainder (which costs more than the trig).
double wrap(double angle) {
  for (int k = 0; k < 2; ++k) {
    if (angle > kPi) {
      angle -= 2.0 * kPi;
    } else if (angle <= -kPi) {
      angle += 2.0 * kPi;
    }
  }
  return angle;
}

bool near(double value, double expected) {
  return std::abs(value - expected) < 1e-9;
}

/// Standard DH link transform from the cosine and sine of theta and alpha.
Pose dhLink(double ct, double st, double ca, double sa, double a, double d) {
  Pose link = Pose::Identity();
  link.matrix() << ct, -st * ca, st * sa, a * ct,  //
      st, ct * ca, -ct * sa, a * st,               //
      0.0, sa, ca, d,                              //
      0.0, 0.0, 0.0, 1.0;
  return link;
}

}  // namespace

UrKinematics::UrKinematics(const DhChain& chain) : chain_(&chain) {
  const auto& j = chain.joints();
  const bool shape = j.size() == 6 && near(j[0].alpha_rad, kPi / 2) && near(j[1].alpha_rad, 0.0) &&
                     near(j[2].alpha_rad, 0.0) && near(j[3].alpha_rad, kPi / 2) &&
                     near(j[4].alpha_rad, -kPi / 2) && near(j[5].alpha_rad, 0.0) &&
                     near(j[0].a_m, 0.0) && near(j[3].a_m, 0.0) && near(j[4].a_m, 0.0) &&
                     near(j[5].a_m, 0.0) && near(j[1].d_m, 0.0) && near(j[2].d_m, 0.0);
  if (!shape) {
    throw std::invalid_argument("the chain does not have the Universal Robots DH structure");
  }
  for (const auto& joint : j) {
    if (!near(joint.theta_offset_rad, 0.0)) {
      throw std::invalid_argument("the UR closed form expects theta offsets of 0");
    }
  }
  d1_ = j[0].d_m;
  a2_ = j[1].a_m;
  a3_ = j[2].a_m;
  d4_ = j[3].d_m;
  d5_ = j[4].d_m;
  d6_ = j[5].d_m;
  base_inverse_ = chain.base().inverse();
  tool_inverse_ = chain.tool().inverse();
}

UrSolutions UrKinematics::solveAll(const Pose& target, double q6_when_singular_rad) const {
  // Trigonometric calls dominate the cost, so sines and cosines are carried
  // along instead of recomputed from the angles wherever they are known.
  UrSolutions out;
  const Pose t06 = base_inverse_ * target * tool_inverse_;
  const Eigen::Vector3d p06 = t06.translation();
  const Eigen::Vector3d z6 = t06.linear().col(2);
  // Wrist centre (origin of frame 5) lies d6 behind the flange along z6. In
  // frame 1 its z coordinate is d4 whatever q2..q4 are, and z1 = (s1, -c1, 0):
  // p05x s1 - p05y c1 = d4, so q1 = psi + asin(d4 / r) or psi + pi - asin(d4 / r).
  const Eigen::Vector3d p05 = p06 - d6_ * z6;
  const double r = std::hypot(p05.x(), p05.y());
  if (r < std::abs(d4_) || r < 1e-12) {
    return out;  // wrist centre inside the shoulder cylinder: unreachable
  }
  const double psi = std::atan2(p05.y(), p05.x());
  const double phi = std::asin(std::clamp(d4_ / r, -1.0, 1.0));
  const std::array<double, 2> q1s{wrap(psi + phi), wrap(psi + kPi - phi)};
  for (const double q1 : q1s) {
    const double s1 = std::sin(q1);
    const double c1 = std::cos(q1);
    // z6 . z1 = cos q5 (q2..q4 turn about z1, so they do not change it).
    const double c5 = std::clamp(z6.x() * s1 - z6.y() * c1, -1.0, 1.0);
    const double s5_abs = std::sqrt(std::max(0.0, 1.0 - c5 * c5));
    // z1 expressed in frame 6 is (s5 c6, -s5 s6, c5).
    const Eigen::Vector3d z1_in_6 = t06.linear().transpose() * Eigen::Vector3d(s1, -c1, 0.0);
    // T16 = A1^-1 T06, with A1 = Rz(q1) Tz(d1) Rx(pi/2).
    const Pose t16 = dhLink(c1, s1, 0.0, 1.0, 0.0, d1_).inverse() * t06;
    const double q5a = std::atan2(s5_abs, c5);
    for (const double sign5 : {1.0, -1.0}) {
      const double s5 = sign5 * s5_abs;
      double c6 = std::cos(q6_when_singular_rad);
      double s6 = std::sin(q6_when_singular_rad);
      double q6 = q6_when_singular_rad;
      if (s5_abs > 1e-10) {
        c6 = z1_in_6.x() / s5;
        s6 = -z1_in_6.y() / s5;
        q6 = std::atan2(s6, c6);
        const double n = std::hypot(c6, s6);
        c6 /= n;
        s6 /= n;
      }
      // Frame 4 in frame 1: a planar 2R arm (a2, a3) in the x-y plane of frame 1.
      const Pose t14 = t16 * dhLink(c6, s6, 1.0, 0.0, 0.0, d6_).inverse() *
                       dhLink(c5, s5, 0.0, -1.0, 0.0, d5_).inverse();
      const double x = t14.translation().x();
      const double y = t14.translation().y();
      const double c3 = (x * x + y * y - a2_ * a2_ - a3_ * a3_) / (2.0 * a2_ * a3_);
      if (std::abs(c3) > 1.0 + 1e-9) {
        continue;  // elbow cannot reach
      }
      const double c3c = std::clamp(c3, -1.0, 1.0);
      const double s3_abs = std::sqrt(std::max(0.0, 1.0 - c3c * c3c));
      const double q3a = std::atan2(s3_abs, c3c);
      const double reach_angle = std::atan2(y, x);
      // R14 = Rz(q2 + q3 + q4) Rx(pi/2): the first column gives q2 + q3 + q4.
      const double q234 = std::atan2(t14.linear()(1, 0), t14.linear()(0, 0));
      for (const double sign3 : {1.0, -1.0}) {
        const double q3 = sign3 * q3a;
        const double q2 = reach_angle - std::atan2(a3_ * sign3 * s3_abs, a2_ + a3_ * c3c);
        UrJoints q;
        q << q1, wrap(q2), wrap(q3), wrap(q234 - q2 - q3), wrap(sign5 * q5a), wrap(q6);
        out.q[static_cast<std::size_t>(out.count++)] = q;
        if (q3a < 1e-12) {
          break;  // elbow straight: the two branches coincide
        }
      }
      if (q5a < 1e-12) {
        break;
      }
    }
  }
  return out;
}

bool UrKinematics::fitToLimits(UrJoints& q, const UrJoints& seed) const {
  const DhChain& chain = *chain_;
  for (int i = 0; i < 6; ++i) {
    const double lo = chain.lower()[i];
    const double hi = chain.upper()[i];
    // Turn nearest the seed, then step towards the limits if it falls outside.
    double best = q[i] + 2.0 * kPi * std::round((seed[i] - q[i]) / (2.0 * kPi));
    if (best > hi + 1e-9) {
      best -= 2.0 * kPi * std::ceil((best - hi - 1e-9) / (2.0 * kPi));
    }
    if (best < lo - 1e-9) {
      best += 2.0 * kPi * std::ceil((lo - 1e-9 - best) / (2.0 * kPi));
    }
    if (best < lo - 1e-9 || best > hi + 1e-9) {
      return false;
    }
    q[i] = best;
  }
  return true;
}

std::optional<UrJoints> UrKinematics::solveNearest(const Pose& target, const UrJoints& seed) const {
  const UrSolutions all = solveAll(target, seed[5]);
  std::optional<UrJoints> best;
  double best_distance = INFINITY;
  for (int k = 0; k < all.count; ++k) {
    UrJoints q = all.q[static_cast<std::size_t>(k)];
    if (!fitToLimits(q, seed)) {
      continue;
    }
    const double distance = (q - seed).norm();
    if (distance < best_distance) {
      best_distance = distance;
      best = q;
    }
  }
  return best;
}

}  // namespace skillsynth::host::kinematics
