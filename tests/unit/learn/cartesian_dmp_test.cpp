// Cartesian DMP (position + quaternion orientation) in the formulation of
// dfki-ric/movement_primitives CartesianDMP: the reference's own imitation and
// temporal-scaling cases (test/test_cartesian_dmp.py: a sigmoid in y and an
// orientation turning from 45 deg about y to 45 deg about z), and properties
// every rollout must have: unit quaternions, the goal reached, q and -q alike.

#include "skillsynth/host/learn/cartesian_dmp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "skillsynth/host/input_error.hpp"

namespace skillsynth::host::learn {
namespace {

constexpr double kPi = 3.141592653589793;

double angleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return quaternionDifference(a, b).norm();
}

/// The reference test's demonstration: 1001 samples over 1 s.
struct Demo {
  std::vector<double> t;
  Eigen::MatrixXd p;
  std::vector<Eigen::Quaterniond> q;
};

Demo referenceDemo(int samples = 1001) {
  Demo d;
  d.p.resize(samples, 3);
  const Eigen::Vector4d start_aa(0.0, 1.0, 0.0, 0.25 * kPi);
  const Eigen::Vector4d goal_aa(0.0, 0.0, 1.0, 0.25 * kPi);
  for (int i = 0; i < samples; ++i) {
    const double t = static_cast<double>(i) / (samples - 1);
    const double sigmoid = 0.5 * (std::tanh(1.5 * kPi * (t - 0.5)) + 1.0);
    d.t.push_back(t);
    d.p.row(i) << 0.6, -0.2 + 0.4 * sigmoid, 0.45;
    Eigen::Vector4d aa = (1.0 - sigmoid) * start_aa + sigmoid * goal_aa;
    const Eigen::Vector3d axis = aa.head<3>().normalized();
    d.q.emplace_back(Eigen::AngleAxisd(aa[3], axis));
  }
  return d;
}

TEST(QuaternionDifference, RotationVectorOfTheShorterWay) {
  const Eigen::Quaterniond a(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond b(Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d d = quaternionDifference(a, b);
  EXPECT_NEAR(d.z(), 0.5, 1e-15);
  EXPECT_NEAR(d.head<2>().norm(), 0.0, 1e-15);
  // -a is the same rotation: the same difference, not the 2 pi - 0.5 one.
  Eigen::Quaterniond minus_a = a;
  minus_a.coeffs() = -a.coeffs();
  EXPECT_NEAR((quaternionDifference(minus_a, b) - d).norm(), 0.0, 1e-15);
  // exp(log) round trip, and a rotation of 3 rad stays 3 rad.
  const Eigen::Vector3d v(1.2, -2.1, 1.5);
  const Eigen::Vector3d back =
      quaternionDifference(quaternionFromRotationVector(v), Eigen::Quaterniond::Identity());
  EXPECT_NEAR((back - v).norm(), 0.0, 1e-14);
}

TEST(CartesianDmp, ReproducesTheReferenceImitationCase) {
  // test_imitate_cartesian_dmp: dt 1 ms, int_dt 0.1 ms, allow_final_velocity,
  // every coordinate of the rollout within 1.5e-2 of the demonstration
  // (numpy's assert_array_almost_equal(decimal=2)).
  const Demo d = referenceDemo();
  DmpParameters params;
  params.allow_final_velocity = true;
  const CartesianDmp dmp = imitateCartesianDmp(d.t, d.p, d.q, params);
  CartesianDmpRolloutOptions ro;
  ro.dt_s = 0.001;
  ro.int_dt_s = 0.0001;
  const CartesianDmpRollout r = rolloutCartesianDmp(dmp, ro);
  ASSERT_EQ(r.t_s.size(), d.t.size());
  double worst_p = 0.0;
  double worst_q = 0.0;
  double worst_angle = 0.0;
  for (std::size_t i = 0; i < d.t.size(); ++i) {
    EXPECT_NEAR(r.t_s[i], d.t[i], 1e-12);
    worst_p = std::max(worst_p, (r.positions.row(static_cast<Eigen::Index>(i)) -
                                 d.p.row(static_cast<Eigen::Index>(i)))
                                    .cwiseAbs()
                                    .maxCoeff());
    worst_q =
        std::max(worst_q, (r.orientations[i].coeffs() - d.q[i].coeffs()).cwiseAbs().maxCoeff());
    worst_angle = std::max(worst_angle, angleBetween(r.orientations[i], d.q[i]));
  }
  EXPECT_LT(worst_p, 1.5e-2);
  EXPECT_LT(worst_p, 2e-3);  // ours: 1 mm
  EXPECT_LT(worst_q, 1.5e-2);
  // Tighter than the reference asks: the orientation follows within 0.6 deg.
  EXPECT_LT(worst_angle, 0.01);
  // The demonstration turns by 1.09 rad between its ends (the sigmoid spans
  // 0.009 .. 0.991 of the way from 45 deg about y to 45 deg about z), so a
  // rollout that stayed put would fail.
  EXPECT_NEAR(angleBetween(d.q.front(), d.q.back()), 1.0859, 1e-4);
  std::printf("worst position %.3g m, quaternion coefficient %.3g, angle %.3g rad\n", worst_p,
              worst_q, worst_angle);
}

TEST(CartesianDmp, KeepsUnitQuaternionsAndReachesANewGoal) {
  const Demo d = referenceDemo(101);
  const CartesianDmp dmp = imitateCartesianDmp(d.t, d.p, d.q);
  CartesianDmpRolloutOptions ro;
  ro.goal_orientation_given = true;
  ro.goal_orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d(1, 1, 0).normalized()));
  ro.goal_position = Eigen::Vector3d(0.3, 0.5, 0.2);
  ro.start_orientation_given = true;
  ro.start_orientation = Eigen::Quaterniond(Eigen::AngleAxisd(-0.5, Eigen::Vector3d::UnitX()));
  ro.run_time_s = 3.0;  // three execution times: the attractor has settled
  const CartesianDmpRollout r = rolloutCartesianDmp(dmp, ro);
  ASSERT_EQ(r.t_s.size(), 301U);
  EXPECT_LT(angleBetween(r.orientations.front(), ro.start_orientation), 1e-15);
  for (const auto& q : r.orientations) {
    ASSERT_NEAR(q.norm(), 1.0, 1e-12);
  }
  EXPECT_LT(angleBetween(r.orientations.back(), ro.goal_orientation), 1e-4);
  EXPECT_LT((r.positions.bottomRows(1).transpose() - ro.goal_position).norm(), 1e-4);
  EXPECT_LT(r.angular_velocity_rad_s.bottomRows(1).norm(), 1e-3);
  // At the execution time itself it is close already (phase 0.01).
  EXPECT_LT(angleBetween(r.orientations[100], ro.goal_orientation), 0.05);
}

TEST(CartesianDmp, TemporalScalingAsTheReference) {
  // test_temporal_scaling: the same DMP run for 1, 2 and 4 s; every other
  // sample of the slower run matches the faster one (|dY| / steps < 1e-3).
  const Demo d = referenceDemo();
  DmpParameters params;
  params.allow_final_velocity = true;
  const CartesianDmp dmp = imitateCartesianDmp(d.t, d.p, d.q, params);
  const auto run = [&](double tau) {
    CartesianDmpRolloutOptions ro;
    ro.execution_time_s = tau;
    ro.int_dt_s = 0.0001;
    return rolloutCartesianDmp(dmp, ro);
  };
  const auto r1 = run(1.0);
  const auto r2 = run(2.0);
  const auto r4 = run(4.0);
  const auto distance = [](const CartesianDmpRollout& fast, const CartesianDmpRollout& slow) {
    double sq = 0.0;
    for (std::size_t i = 0; i < fast.t_s.size(); ++i) {
      const auto j = static_cast<Eigen::Index>(2 * i);
      sq +=
          (fast.positions.row(static_cast<Eigen::Index>(i)) - slow.positions.row(j)).squaredNorm() +
          (fast.orientations[i].coeffs() - slow.orientations[2 * i].coeffs()).squaredNorm();
    }
    return std::sqrt(sq) / static_cast<double>(fast.t_s.size());
  };
  ASSERT_EQ(r2.t_s.size(), 2 * r1.t_s.size() - 1);
  EXPECT_LT(distance(r1, r2), 1e-3);
  EXPECT_LT(distance(r2, r4), 1e-3);
}

TEST(CartesianDmp, ConstantOrientationStaysPutAndSignFlipsDoNotMatter) {
  Demo d = referenceDemo(101);
  const Eigen::Quaterniond fixed(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()));
  for (std::size_t i = 0; i < d.q.size(); ++i) {
    d.q[i] = fixed;
    if (i % 2 == 1) {
      d.q[i].coeffs() = -fixed.coeffs();  // the same orientation, as mocap may give it
    }
  }
  const CartesianDmp dmp = imitateCartesianDmp(d.t, d.p, d.q);
  EXPECT_LT(dmp.orientation_weights.cwiseAbs().maxCoeff(), 1e-9);
  const CartesianDmpRollout r = rolloutCartesianDmp(dmp);
  for (const auto& q : r.orientations) {
    EXPECT_LT(angleBetween(q, fixed), 1e-9);
  }
}

TEST(CartesianDmp, JsonRoundTripGivesTheSameRollout) {
  const Demo d = referenceDemo(101);
  const CartesianDmp dmp = imitateCartesianDmp(d.t, d.p, d.q);
  const CartesianDmp back = cartesianDmpFromJson(cartesianDmpToJson(dmp), "mem.json");
  const auto a = rolloutCartesianDmp(dmp);
  const auto b = rolloutCartesianDmp(back);
  ASSERT_EQ(a.t_s.size(), b.t_s.size());
  EXPECT_LT((a.positions - b.positions).cwiseAbs().maxCoeff(), 1e-12);
  for (std::size_t i = 0; i < a.orientations.size(); ++i) {
    EXPECT_LT(angleBetween(a.orientations[i], b.orientations[i]), 1e-9);
  }
  EXPECT_THROW((void)cartesianDmpFromJson("{\"format\": \"skillsynth-dmp-1\"}", "x.json"),
               InputError);
}

TEST(CartesianDmp, RefusesBadInput) {
  const Demo d = referenceDemo(11);
  std::vector<Eigen::Quaterniond> q = d.q;
  q[3].coeffs() *= 1.1;
  EXPECT_THROW((void)imitateCartesianDmp(d.t, d.p, q), std::invalid_argument);
  EXPECT_THROW((void)imitateCartesianDmp(d.t, d.p.leftCols(2), d.q), std::invalid_argument);
  std::vector<double> t = d.t;
  t[4] = t[3];
  EXPECT_THROW((void)imitateCartesianDmp(t, d.p, d.q), std::invalid_argument);
  const CartesianDmp dmp = imitateCartesianDmp(d.t, d.p, d.q);
  CartesianDmpRolloutOptions ro;
  ro.int_dt_s = 0.0;
  EXPECT_THROW((void)rolloutCartesianDmp(dmp, ro), std::invalid_argument);
}

}  // namespace
}  // namespace skillsynth::host::learn
