#include "skillsynth/host/kinematics/ur_ik.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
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

// The steps of the closed form, in the order solveAll takes them. Its cost is
// dominated by libm calls, so every sine and cosine that follows from a known
// vector is taken from it instead of from its angle, branch pairs share one
// atan2 (the second differs by a sign or by pi), and the link transforms are
// never formed: only the few entries the elbow needs are written out.

/// The target in the DH frames (base and tool already taken off): the
/// flange's axes in frame 0, and the wrist centre (origin of frame 5), which
/// lies d6 behind the flange along z6.
struct Flange {
  Eigen::Vector3d x6;
  Eigen::Vector3d y6;
  Eigen::Vector3d z6;
  double p05x = 0.0;
  double p05y = 0.0;
  double p05z = 0.0;
};

inline Flange flangeOf(const Pose& t06, double d6) {
  const Eigen::Matrix3d r06 = t06.linear();
  const Eigen::Vector3d p06 = t06.translation();
  Flange f;
  f.x6 = r06.col(0);
  f.y6 = r06.col(1);
  f.z6 = r06.col(2);
  f.p05x = p06.x() - d6 * f.z6.x();
  f.p05y = p06.y() - d6 * f.z6.y();
  f.p05z = p06.z() - d6 * f.z6.z();
  return f;
}

/// Where joint 1 must put the wrist centre's plane. In frame 1 the wrist
/// centre's z coordinate is d4 whatever q2..q4 are, and z1 = (s1, -c1, 0):
/// p05x s1 - p05y c1 = d4, so q1 = psi + phi or psi + pi - phi with
/// sin(phi) = d4 / r, psi the azimuth of the wrist centre.
struct ShoulderPlane {
  double c_psi = 0.0;
  double s_psi = 0.0;
  double s_phi = 0.0;
  double c_phi = 0.0;
};

/// nullopt when the wrist centre is inside the shoulder cylinder: unreachable.
inline std::optional<ShoulderPlane> shoulderPlaneOf(const Flange& f, double d4) {
  const double r2 = f.p05x * f.p05x + f.p05y * f.p05y;
  if (r2 < d4 * d4 || r2 < 1e-24) {
    return std::nullopt;
  }
  const double inv_r = 1.0 / std::sqrt(r2);
  ShoulderPlane p;
  p.c_psi = f.p05x * inv_r;
  p.s_psi = f.p05y * inv_r;
  p.s_phi = d4 * inv_r;
  p.c_phi = std::sqrt(std::max(0.0, 1.0 - p.s_phi * p.s_phi));
  return p;
}

/// Joint 1 on one branch, with its sine and cosine.
struct Shoulder {
  double s1 = 0.0;
  double c1 = 0.0;
  double q1 = 0.0;
};

/// `branch1` +1 takes phi, -1 takes pi - phi: same sine, opposite cosine.
inline Shoulder shoulderOf(const ShoulderPlane& p, double branch1) {
  const double c_phi_b = branch1 * p.c_phi;
  Shoulder s;
  s.s1 = p.s_psi * c_phi_b + p.c_psi * p.s_phi;
  s.c1 = p.c_psi * c_phi_b - p.s_psi * p.s_phi;
  s.q1 = std::atan2(s.s1, s.c1);
  if (s.q1 <= -kPi) {
    s.q1 = kPi;
  }
  return s;
}

/// Joints 5 and 6 and q2 + q3 + q4 on the wrist branch with sin q5 >= 0.
struct Wrist {
  double c5 = 0.0;
  double s5_abs = 0.0;
  double q5a = 0.0;
  bool singular = false;  ///< sin q5 = 0: q6 is free and takes the caller's angle
  double c6 = 0.0;
  double s6 = 0.0;
  double q6 = 0.0;
  double q234 = 0.0;
};

inline Wrist wristOf(const Flange& f, const Shoulder& sh, double q6_when_singular_rad) {
  const Eigen::Vector3d& x6 = f.x6;
  const Eigen::Vector3d& y6 = f.y6;
  const Eigen::Vector3d& z6 = f.z6;
  const double s1 = sh.s1;
  const double c1 = sh.c1;
  Wrist w;
  // z1 in frame 6 is (s5 c6, -s5 s6, c5): cos q5 = z6 . z1 (q2..q4 turn
  // about z1), and |sin q5| and q6 come from its x, y components.
  const double zx = x6.x() * s1 - x6.y() * c1;
  const double zy = y6.x() * s1 - y6.y() * c1;
  w.c5 = std::clamp(z6.x() * s1 - z6.y() * c1, -1.0, 1.0);
  w.s5_abs = std::sqrt(zx * zx + zy * zy);
  w.q5a = std::atan2(w.s5_abs, w.c5);
  w.singular = !(w.s5_abs > 1e-10);
  if (w.singular) {
    // Rare: only here does q6 come from an angle rather than a vector.
    w.c6 = std::cos(q6_when_singular_rad);
    w.s6 = std::sin(q6_when_singular_rad);
    w.q6 = wrap(q6_when_singular_rad);
  } else {
    w.c6 = zx / w.s5_abs;
    w.s6 = -zy / w.s5_abs;
    w.q6 = std::atan2(w.s6, w.c6);
  }
  // R14 = Rz(q2 + q3 + q4) Rx(pi/2): its first column u (the x axis of
  // frame 4, c5 (c6 x6 - s6 y6) - s5 z6 in frame 0) gives q2 + q3 + q4. The
  // other wrist branch (s5, c6, s6 all negated) negates u: q234 + pi.
  // Shoulder frame 1 seen from frame 0 is Rz(q1) Tz(d1) Rx(pi/2): a vector v
  // of frame 0 has frame-1 coordinates (c1 vx + s1 vy, vz, s1 vx - c1 vy).
  const double ux = w.c5 * (w.c6 * x6.x() - w.s6 * y6.x()) - w.s5_abs * z6.x();
  const double uy = w.c5 * (w.c6 * x6.y() - w.s6 * y6.y()) - w.s5_abs * z6.y();
  const double uz = w.c5 * (w.c6 * x6.z() - w.s6 * y6.z()) - w.s5_abs * z6.z();
  w.q234 = std::atan2(uz, c1 * ux + s1 * uy);
  return w;
}

/// The wrist on one branch: `sign5` +1 as wristOf found it, -1 with sin q5 negated.
struct WristBranch {
  double q5 = 0.0;
  double c6 = 0.0;
  double s6 = 0.0;
  double q6 = 0.0;
  double q234 = 0.0;
};

inline WristBranch wristBranchOf(const Flange& f, const Shoulder& sh, const Wrist& w,
                                 double sign5) {
  WristBranch b{0.0, w.c6, w.s6, w.q6, w.q234};
  if (!w.singular && sign5 < 0.0) {
    // s5 -> -s5 flips (c6, s6): q6 + pi.
    b.c6 = -b.c6;
    b.s6 = -b.s6;
    b.q6 = b.q6 > 0.0 ? b.q6 - kPi : b.q6 + kPi;
    b.q234 += kPi;
  } else if (w.singular && sign5 < 0.0) {
    // s5 -> -s5 with (c6, s6) kept: u changes, so its angle is recomputed.
    const Eigen::Vector3d& x6 = f.x6;
    const Eigen::Vector3d& y6 = f.y6;
    const Eigen::Vector3d& z6 = f.z6;
    const double vx = w.c5 * (b.c6 * x6.x() - b.s6 * y6.x()) + w.s5_abs * z6.x();
    const double vy = w.c5 * (b.c6 * x6.y() - b.s6 * y6.y()) + w.s5_abs * z6.y();
    const double vz = w.c5 * (b.c6 * x6.z() - b.s6 * y6.z()) + w.s5_abs * z6.z();
    b.q234 = std::atan2(vz, sh.c1 * vx + sh.s1 * vy);
  }
  b.q5 = sign5 * w.q5a;
  if (b.q5 <= -kPi) {
    b.q5 = kPi;
  }
  return b;
}

/// The links the elbow's planar 2R problem needs, with the two terms of its
/// law of cosines computed once per solve.
struct ElbowLinks {
  double d1 = 0.0;
  double d5 = 0.0;
  double a2 = 0.0;
  double a3 = 0.0;
  double a_sq = 0.0;       ///< a2^2 + a3^2
  double inv_2a2a3 = 0.0;  ///< 1 / (2 a2 a3)
};

/// Joints 2 and 3 with the elbow up (the other branch negates q3 and the
/// elbow angle).
struct Elbow {
  double q3a = 0.0;
  double reach_angle = 0.0;
  double elbow_angle = 0.0;
};

/// nullopt when the elbow cannot reach frame 4's origin.
inline std::optional<Elbow> elbowOf(const Flange& f, const Shoulder& sh, const WristBranch& b,
                                    const ElbowLinks& l) {
  const Eigen::Vector3d& x6 = f.x6;
  const Eigen::Vector3d& y6 = f.y6;
  // T14 = T16 (A5 A6)^-1. Its origin is the wrist centre moved by d5
  // along s6 x6 + c6 y6 (frame 0); only its frame-1 x, y are needed.
  const double ox = f.p05x + l.d5 * (b.s6 * x6.x() + b.c6 * y6.x());
  const double oy = f.p05y + l.d5 * (b.s6 * x6.y() + b.c6 * y6.y());
  const double oz = f.p05z + l.d5 * (b.s6 * x6.z() + b.c6 * y6.z());
  // Frame 4 in frame 1: a planar 2R arm (a2, a3) in the x-y plane of frame 1.
  const double x = sh.c1 * ox + sh.s1 * oy;
  const double y = oz - l.d1;
  const double c3 = (x * x + y * y - l.a_sq) * l.inv_2a2a3;
  if (std::abs(c3) > 1.0 + 1e-9) {
    return std::nullopt;
  }
  const double c3c = std::clamp(c3, -1.0, 1.0);
  const double s3_abs = std::sqrt(std::max(0.0, 1.0 - c3c * c3c));
  Elbow e;
  e.q3a = std::atan2(s3_abs, c3c);
  e.reach_angle = std::atan2(y, x);
  // Elbow up and down differ only in the sign of s3, so of this angle.
  e.elbow_angle = std::atan2(l.a3 * s3_abs, l.a2 + l.a3 * c3c);
  return e;
}

/// Appends the elbow-up and elbow-down solutions (one when the elbow is straight).
inline void appendElbowBranches(UrSolutions& out, const Shoulder& sh, const WristBranch& b,
                                const Elbow& e) {
  for (const double sign3 : {1.0, -1.0}) {
    const double q3 = sign3 * e.q3a;
    const double q2 = e.reach_angle - sign3 * e.elbow_angle;
    UrJoints& q = out.q[static_cast<std::size_t>(out.count++)];
    q[0] = sh.q1;
    q[1] = wrap(q2);
    q[2] = q3;
    q[3] = wrap(b.q234 - q2 - q3);
    q[4] = b.q5;
    q[5] = b.q6;
    if (e.q3a < 1e-12) {
      break;  // elbow straight: the two branches coincide
    }
  }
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
  // About 22 atan2 and 7 sqrt for 8 solutions (see the steps above).
  UrSolutions out;
  const Flange f =
      plain_ ? flangeOf(target, d6_) : flangeOf(base_inverse_ * target * tool_inverse_, d6_);
  const std::optional<ShoulderPlane> plane = shoulderPlaneOf(f, d4_);
  if (!plane) {
    return out;
  }
  const ElbowLinks links{d1_, d5_, a2_, a3_, a2_ * a2_ + a3_ * a3_, 1.0 / (2.0 * a2_ * a3_)};
  for (const double branch1 : {1.0, -1.0}) {
    const Shoulder sh = shoulderOf(*plane, branch1);
    const Wrist w = wristOf(f, sh, q6_when_singular_rad);
    for (const double sign5 : {1.0, -1.0}) {
      const WristBranch b = wristBranchOf(f, sh, w, sign5);
      const std::optional<Elbow> e = elbowOf(f, sh, b, links);
      if (!e) {
        continue;  // elbow cannot reach
      }
      appendElbowBranches(out, sh, b, *e);
      if (w.q5a < 1e-12) {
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
