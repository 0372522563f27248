// DMP against the reference dfki-ric/movement_primitives: its published phase
// values and imitation tests, and values computed by the reference itself on
// the same input (movement_primitives at commit of the fetched snapshot, pure
// Python RK4 step, numpy 1.24; the script is described in docs/learning.md).

#include "skillsynth/host/learn/dmp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "skillsynth/host/input_error.hpp"

namespace skillsynth::host::learn {
namespace {

TEST(DmpPhase, ReachesOneHundredthAtTheExecutionTime) {
  // Reference: canonical_system_alpha(0.01, 1, 0) and phase(t) at t = 0, 0.1, ..., 1.
  const double expected[] = {1.0,
                             0.6309573444801932,
                             0.39810717055349726,
                             0.251188643150958,
                             0.15848931924611137,
                             0.10000000000000002,
                             0.06309573444801932,
                             0.03981071705534973,
                             0.025118864315095805,
                             0.01584893192461114,
                             0.010000000000000004};
  for (int i = 0; i <= 10; ++i) {
    EXPECT_NEAR(dmpPhase(0.1 * i, 1.0), expected[i], 1e-14) << "t = " << 0.1 * i;
  }
  EXPECT_NEAR(dmpPhase(1.5, 3.0), 0.1, 1e-14);  // half the duration of any length
}

TEST(DmpBasis, CentresAndWidthsAsTheReference) {
  const DmpBasis b = makeDmpBasis({});
  const double centres[] = {1.0,
                            0.599484250318941,
                            0.3593813663804628,
                            0.21544346900318842,
                            0.12915496650148844,
                            0.07742636826811271,
                            0.046415888336127815,
                            0.027825594022071264,
                            0.0166810053720006,
                            0.010000000000000004};
  const double widths[] = {1.3910576952867038, 3.870700669032592,  10.770454539746037,
                           29.969429545614762, 83.39171796093416,  232.04240887840294,
                           645.6717865353885,  1796.6201003639164, 4999.202152461918,
                           4999.202152461918};
  ASSERT_EQ(b.centres.size(), 10);
  for (int i = 0; i < 10; ++i) {
    EXPECT_NEAR(b.centres[i], centres[i], 1e-14);
    EXPECT_NEAR(b.widths[i], widths[i], 1e-9 * widths[i]);
  }
  // Neighbours overlap at 0.8: psi_i(c_{i+1}) = 0.8.
  EXPECT_NEAR(std::exp(-b.widths[3] * std::pow(b.centres[4] - b.centres[3], 2)), 0.8, 1e-12);
}

// The reference's same-input run: 2-D demo over 1 s at 101 samples.
struct Demo {
  std::vector<double> t;
  Eigen::MatrixXd y;
};
Demo twoDimensionalDemo() {
  Demo d;
  d.y.resize(101, 2);
  for (int i = 0; i <= 100; ++i) {
    const double t = i / 100.0;
    d.t.push_back(t);
    d.y(i, 0) = std::cos(2.5 * M_PI * t);
    d.y(i, 1) = 0.5 + std::sin(1.5 * M_PI * t) * t;
  }
  return d;
}

TEST(DmpImitation, WeightsAndRolloutsMatchTheReferenceOnTheSameInput) {
  const Demo demo = twoDimensionalDemo();
  const Dmp dmp = imitateDmp(demo.t, demo.y);
  const double w_ref[2][10] = {
      {236.1022285622385, -100.28909310524037, -794.5401029080236, -1790.9529070254514,
       -838.4401380148252, 3566.7091128285447, 11748.024076795464, 11701.083218578984,
       28574.15441542722, -75812.63715673894},
      {77.84589006955754, 311.5209831505003, 703.3157676453798, 1446.374361230913,
       2331.198509590123, 3022.9830476593875, 2056.316916257625, -374.25177899004933,
       -8692.671767169453, -878.7114326709407}};
  for (int d = 0; d < 2; ++d) {
    for (int k = 0; k < 10; ++k) {
      EXPECT_NEAR(dmp.weights(d, k), w_ref[d][k], 1e-6 * std::abs(w_ref[d][k]) + 1e-6)
          << d << "," << k;
    }
  }
  // Same start, goal and duration: every tenth sample of the 101.
  const double same_ref[11][2] = {{1.0, 0.5},
                                  {0.6738523524936222, 0.5506814794188413},
                                  {-0.06311126145586353, 0.6728778062339463},
                                  {-0.7538141160064377, 0.8068866831621204},
                                  {-0.9944427902736476, 0.8827208846029814},
                                  {-0.6501510692735126, 0.8437325764540571},
                                  {0.08067810632628941, 0.6600217865890503},
                                  {0.7552508981446358, 0.3574364110946898},
                                  {1.0033039438495281, -0.007827056414426471},
                                  {0.6284010415319461, -0.3298589984048542},
                                  {0.043402564544263784, -0.4937197029295694}};
  const DmpRollout same = rolloutDmp(dmp);
  ASSERT_EQ(same.t_s.size(), 101U);
  for (int i = 0; i <= 10; ++i) {
    EXPECT_NEAR(same.y(10 * i, 0), same_ref[i][0], 1e-9) << i;
    EXPECT_NEAR(same.y(10 * i, 1), same_ref[i][1], 1e-9) << i;
  }
  // New start (0.2, -0.3), goal (1.5, 0.8), duration 2 s: every twentieth of 201.
  const double new_ref[11][2] = {{0.2, -0.3},
                                 {0.7126991500679507, 0.49344935131341366},
                                 {0.8105606244585971, 1.363368332574337},
                                 {0.5134080877373385, 1.866763708632497},
                                 {0.4095824260402038, 2.0965874255676895},
                                 {0.7884000665750331, 2.1196665255184426},
                                 {1.5303777771664735, 1.9626375122827013},
                                 {2.225743975641887, 1.671175434927723},
                                 {2.504690457568982, 1.3098406903118036},
                                 {2.157232902922252, 0.9823805485108299},
                                 {1.5686383220479343, 0.8108627580955693}};
  DmpRolloutOptions o;
  o.start = Eigen::Vector2d(0.2, -0.3);
  o.goal = Eigen::Vector2d(1.5, 0.8);
  o.execution_time_s = 2.0;
  const DmpRollout moved = rolloutDmp(dmp, o);
  ASSERT_EQ(moved.t_s.size(), 201U);
  EXPECT_NEAR(moved.t_s.back(), 2.0, 1e-12);
  for (int i = 0; i <= 10; ++i) {
    EXPECT_NEAR(moved.y(20 * i, 0), new_ref[i][0], 1e-9) << i;
    EXPECT_NEAR(moved.y(20 * i, 1), new_ref[i][1], 1e-9) << i;
  }
}

TEST(DmpImitation, ReferenceTestCosineReproducesTheDemoAndReachesNewGoals) {
  // The reference's test_dmp1d_imitation: cos(2 pi t), 30 weights, dt 1 ms.
  Demo d;
  d.y.resize(1001, 1);
  for (int i = 0; i <= 1000; ++i) {
    d.t.push_back(i / 1000.0);
    d.y(i, 0) = std::cos(2.0 * M_PI * d.t.back());
  }
  DmpParameters p;
  p.weights_per_dimension = 30;
  const Dmp dmp = imitateDmp(d.t, d.y, p);
  DmpRolloutOptions o;
  o.dt_s = 0.001;
  const DmpRollout r = rolloutDmp(dmp, o);
  ASSERT_EQ(r.y.rows(), 1001);
  EXPECT_LT((r.y - d.y).cwiseAbs().maxCoeff(), 1.5e-2);  // assert_array_almost_equal, decimal 2
  o.start = Eigen::VectorXd::Constant(1, 1.0);
  o.goal = Eigen::VectorXd::Constant(1, 0.5);
  const DmpRollout g = rolloutDmp(dmp, o);
  EXPECT_NEAR(g.y(0, 0), 1.0, 1.5e-4);
  EXPECT_NEAR(g.y(g.y.rows() - 1, 0), 0.5, 1.5e-4);
}

TEST(DmpImitation, JsonRoundTripAndBadFiles) {
  const Demo demo = twoDimensionalDemo();
  const Dmp dmp = imitateDmp(demo.t, demo.y, {}, {"x", "y"});
  const Dmp back = dmpFromJson(dmpToJson(dmp), "mem.json");
  EXPECT_EQ(back.names, dmp.names);
  EXPECT_EQ(back.weights, dmp.weights);
  EXPECT_EQ(back.start, dmp.start);
  EXPECT_EQ(back.execution_time_s, dmp.execution_time_s);
  EXPECT_THROW((void)dmpFromJson("{", "bad.json"), InputError);
  EXPECT_THROW((void)dmpFromJson(R"({"format":"other"})", "bad.json"), InputError);
  std::string text = dmpToJson(dmp);
  text.replace(text.find("\"goal\""), 6, "\"gaol\"");
  try {
    (void)dmpFromJson(text, "bad.json");
    FAIL() << "a missing goal must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json: goal"), std::string::npos) << e.what();
  }
}

TEST(DmpImitation, RejectsBadInput) {
  EXPECT_THROW((void)imitateDmp({0.0, 1.0}, Eigen::MatrixXd::Zero(2, 1)), std::invalid_argument);
  EXPECT_THROW((void)imitateDmp({0.0, 1.0, 1.0}, Eigen::MatrixXd::Zero(3, 1)),
               std::invalid_argument);
  const Demo demo = twoDimensionalDemo();
  const Dmp dmp = imitateDmp(demo.t, demo.y);
  DmpRolloutOptions o;
  o.goal = Eigen::VectorXd::Zero(3);
  EXPECT_THROW((void)rolloutDmp(dmp, o), std::invalid_argument);
}

}  // namespace
}  // namespace skillsynth::host::learn
