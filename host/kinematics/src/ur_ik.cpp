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

/// Moves `angle` by whole turns to lie nearest `seed`, then into [lo, hi]
/// (limits already widened by the tolerance); false when no turn fits. The
/// solver's angles are in (-pi, pi] and seeds are usually within a turn or
/// two of them, so a step replaces the division and rounding.
inline bool fitAngle(double& angle, double seed, double lo, double hi) {
  constexpr double kTurn = 2.0 * kPi;
  double best = angle;
  const double diff = seed - best;
  if (diff > kPi) {
    best += diff < 3.0 * kPi ? kTurn : kTurn * std::round(diff / kTurn);
  } else if (diff < -kPi) {
    best -= diff > -3.0 * kPi ? kTurn : -kTurn * std::round(diff / kTurn);
  }
  if (best > hi) {
    best -= kTurn * std::ceil((best - hi) / kTurn);
  }
  if (best < lo) {
    best += kTurn * std::ceil((lo - best) / kTurn);
  }
  if (best < lo || best > hi) {
    return false;
  }
  angle = best;
  return true;
}

bool near(double value, double expected) {
  return std::abs(value - expected) < 1e-9;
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
  plain_ = chain.base().matrix() == Eigen::Matrix4d::Identity() &&
           chain.tool().matrix() == Eigen::Matrix4d::Identity();
  for (std::size_t i = 0; i < 6; ++i) {
    // Widened once here by the limit tolerance (1e-9 rad) instead of per test.
    lower_[i] = chain.lower()[static_cast<int>(i)] - 1e-9;
    upper_[i] = chain.upper()[static_cast<int>(i)] + 1e-9;
  }
}

UrSolutions UrKinematics::solveAll(const Pose& target, double q6_when_singular_rad) const {
  // Cost is dominated by libm calls, so every sine and cosine that follows
  // from a known vector is taken from it instead of from its angle, branch
  // pairs share one atan2 (the second differs by a sign or by pi), and the
  // link transforms are never formed: only the few entries the elbow needs
  // are written out below. About 22 atan2 and 7 sqrt for 8 solutions.
  UrSolutions out;
  Eigen::Matrix3d r06;
  Eigen::Vector3d p06;
  if (plain_) {
    r06 = target.linear();
    p06 = target.translation();
  } else {
    const Pose t06 = base_inverse_ * target * tool_inverse_;
    r06 = t06.linear();
    p06 = t06.translation();
  }
  const Eigen::Vector3d x6 = r06.col(0);
  const Eigen::Vector3d y6 = r06.col(1);
  const Eigen::Vector3d z6 = r06.col(2);
  // Wrist centre (origin of frame 5) lies d6 behind the flange along z6. In
  // frame 1 its z coordinate is d4 whatever q2..q4 are, and z1 = (s1, -c1, 0):
  // p05x s1 - p05y c1 = d4, so q1 = psi + phi or psi + pi - phi with
  // sin(phi) = d4 / r, psi the azimuth of the wrist centre.
  const double p05x = p06.x() - d6_ * z6.x();
  const double p05y = p06.y() - d6_ * z6.y();
  const double p05z = p06.z() - d6_ * z6.z();
  const double r2 = p05x * p05x + p05y * p05y;
  if (r2 < d4_ * d4_ || r2 < 1e-24) {
    return out;  // wrist centre inside the shoulder cylinder: unreachable
  }
  const double inv_r = 1.0 / std::sqrt(r2);
  const double c_psi = p05x * inv_r;
  const double s_psi = p05y * inv_r;
  const double s_phi = d4_ * inv_r;
  const double c_phi = std::sqrt(std::max(0.0, 1.0 - s_phi * s_phi));
  const double a_sq = a2_ * a2_ + a3_ * a3_;
  const double inv_2a2a3 = 1.0 / (2.0 * a2_ * a3_);
  for (const double branch1 : {1.0, -1.0}) {
    // phi or pi - phi: same sine, opposite cosine.
    const double c_phi_b = branch1 * c_phi;
    const double s1 = s_psi * c_phi_b + c_psi * s_phi;
    const double c1 = c_psi * c_phi_b - s_psi * s_phi;
    double q1 = std::atan2(s1, c1);
    if (q1 <= -kPi) {
      q1 = kPi;
    }
    // z1 in frame 6 is (s5 c6, -s5 s6, c5): cos q5 = z6 . z1 (q2..q4 turn
    // about z1), and |sin q5| and q6 come from its x, y components.
    const double zx = x6.x() * s1 - x6.y() * c1;
    const double zy = y6.x() * s1 - y6.y() * c1;
    const double c5 = std::clamp(z6.x() * s1 - z6.y() * c1, -1.0, 1.0);
    const double s5_abs = std::sqrt(zx * zx + zy * zy);
    const double q5a = std::atan2(s5_abs, c5);
    const bool singular = !(s5_abs > 1e-10);
    double c6p = 0.0;
    double s6p = 0.0;
    double q6p = 0.0;
    if (singular) {
      // Rare: only here does q6 come from an angle rather than a vector.
      c6p = std::cos(q6_when_singular_rad);
      s6p = std::sin(q6_when_singular_rad);
      q6p = wrap(q6_when_singular_rad);
    } else {
      c6p = zx / s5_abs;
      s6p = -zy / s5_abs;
      q6p = std::atan2(s6p, c6p);
    }
    // R14 = Rz(q2 + q3 + q4) Rx(pi/2): its first column u (the x axis of
    // frame 4, c5 (c6 x6 - s6 y6) - s5 z6 in frame 0) gives q2 + q3 + q4. The
    // other wrist branch (s5, c6, s6 all negated) negates u: q234 + pi.
    const double ux = c5 * (c6p * x6.x() - s6p * y6.x()) - s5_abs * z6.x();
    const double uy = c5 * (c6p * x6.y() - s6p * y6.y()) - s5_abs * z6.y();
    const double uz = c5 * (c6p * x6.z() - s6p * y6.z()) - s5_abs * z6.z();
    const double q234p = std::atan2(uz, c1 * ux + s1 * uy);
    // Shoulder frame 1 seen from frame 0 is Rz(q1) Tz(d1) Rx(pi/2): a vector v
    // of frame 0 has frame-1 coordinates (c1 vx + s1 vy, vz, s1 vx - c1 vy).
    for (const double sign5 : {1.0, -1.0}) {
      double c6 = c6p;
      double s6 = s6p;
      double q6 = q6p;
      double q234 = q234p;
      if (!singular && sign5 < 0.0) {
        // s5 -> -s5 flips (c6, s6): q6 + pi.
        c6 = -c6;
        s6 = -s6;
        q6 = q6 > 0.0 ? q6 - kPi : q6 + kPi;
        q234 += kPi;
      } else if (singular && sign5 < 0.0) {
        // s5 -> -s5 with (c6, s6) kept: u changes, so its angle is recomputed.
        const double vx = c5 * (c6 * x6.x() - s6 * y6.x()) + s5_abs * z6.x();
        const double vy = c5 * (c6 * x6.y() - s6 * y6.y()) + s5_abs * z6.y();
        const double vz = c5 * (c6 * x6.z() - s6 * y6.z()) + s5_abs * z6.z();
        q234 = std::atan2(vz, c1 * vx + s1 * vy);
      }
      // T14 = T16 (A5 A6)^-1. Its origin is the wrist centre moved by d5
      // along s6 x6 + c6 y6 (frame 0); only its frame-1 x, y are needed.
      const double ox = p05x + d5_ * (s6 * x6.x() + c6 * y6.x());
      const double oy = p05y + d5_ * (s6 * x6.y() + c6 * y6.y());
      const double oz = p05z + d5_ * (s6 * x6.z() + c6 * y6.z());
      // Frame 4 in frame 1: a planar 2R arm (a2, a3) in the x-y plane of frame 1.
      const double x = c1 * ox + s1 * oy;
      const double y = oz - d1_;
      const double c3 = (x * x + y * y - a_sq) * inv_2a2a3;
      if (std::abs(c3) > 1.0 + 1e-9) {
        continue;  // elbow cannot reach
      }
      const double c3c = std::clamp(c3, -1.0, 1.0);
      const double s3_abs = std::sqrt(std::max(0.0, 1.0 - c3c * c3c));
      const double q3a = std::atan2(s3_abs, c3c);
      const double reach_angle = std::atan2(y, x);
      // Elbow up and down differ only in the sign of s3, so of this angle.
      const double elbow_angle = std::atan2(a3_ * s3_abs, a2_ + a3_ * c3c);
      double q5 = sign5 * q5a;
      if (q5 <= -kPi) {
        q5 = kPi;
      }
      for (const double sign3 : {1.0, -1.0}) {
        const double q3 = sign3 * q3a;
        const double q2 = reach_angle - sign3 * elbow_angle;
        UrJoints& q = out.q[static_cast<std::size_t>(out.count++)];
        q[0] = q1;
        q[1] = wrap(q2);
        q[2] = q3;
        q[3] = wrap(q234 - q2 - q3);
        q[4] = q5;
        q[5] = q6;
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
  for (int i = 0; i < 6; ++i) {
    if (!fitJoint(q[i], seed[i], i)) {
      return false;
    }
  }
  return true;
}

bool UrKinematics::fitJoint(double& angle, double seed, int i) const {
  const auto k = static_cast<std::size_t>(i);
  return fitAngle(angle, seed, lower_[k], upper_[k]);
}

std::optional<UrJoints> UrKinematics::solveNearest(const Pose& target, const UrJoints& seed) const {
  const UrSolutions all = solveAll(target, seed[5]);
  int best_k = -1;
  UrJoints best;
  double best_sq = INFINITY;
  for (int k = 0; k < all.count; ++k) {
    UrJoints q = all.q[static_cast<std::size_t>(k)];
    // Squared distance, given up as soon as it cannot beat the best so far.
    double sq = 0.0;
    bool ok = true;
    for (int i = 0; i < 6 && ok; ++i) {
      const auto j = static_cast<std::size_t>(i);
      ok = fitAngle(q[i], seed[i], lower_[j], upper_[j]);
      const double e = q[i] - seed[i];
      sq += e * e;
      ok = ok && sq < best_sq;
    }
    if (ok) {
      best_sq = sq;
      best = q;
      best_k = k;
    }
  }
  if (best_k < 0) {
    return std::nullopt;
  }
  return best;
}

}  // namespace skillsynth::host::kinematics
