// Segmentation (issue 14): vMCI against the reference's own cases and its
// output on a shipped run, the marginal likelihood against the Student-t
// density computed by hand, the bell-shape rejection, the preprocessing, the
// numpy-compatible draws, the speed-minima baseline and the scoring.

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "skillsynth/host/learn/change_point_score.hpp"
#include "skillsynth/host/learn/demonstration.hpp"
#include "skillsynth/host/learn/mt_uniform.hpp"
#include "skillsynth/host/learn/segment_evidence.hpp"
#include "skillsynth/host/learn/speed_minima.hpp"
#include "skillsynth/host/learn/vmci.hpp"
#include "skillsynth/host/learn/vmci_preprocessing.hpp"
#include "skillsynth/host/mocap_tsv.hpp"
#include "test_dirs.hpp"

namespace skillsynth::host::learn {
namespace {

std::string sourceFile(const std::string& relative) {
  return std::string(skillsynth::test::sourceDir()) + "/" + relative;
}

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> t;
  for (int i = 0; i < n; ++i) {
    t.push_back(a + (b - a) * i / (n - 1));
  }
  return t;
}

TEST(Vmci, FifteenOnesThenTenTwosGiveTheReferenceChangePoints) {
  // test/test_segmentation.py of dfki-ric/vMCI_segmentation: positions 1 for
  // 15 samples then 2 for 10 (3-D), speed 0 then the first difference,
  // t = linspace(0, 2, 25), normalised, VMCI(1): change points 0, 16, 24.
  Eigen::MatrixXd pos(25, 3);
  pos.topRows(15).setOnes();
  pos.bottomRows(10).setConstant(2.0);
  Eigen::VectorXd vel = Eigen::VectorXd::Zero(25);
  for (int i = 1; i < 25; ++i) {
    vel(i) = pos(i, 0) - pos(i - 1, 0);
  }
  const NormalizedData n = normalizeDifferences(pos, vel);
  const VmciResult r = segmentVmci(n.position, n.speed, linspace(0.0, 2.0, 25));
  EXPECT_EQ(r.change_points, (std::vector<int>{0, 16, 24}));
  EXPECT_EQ(r.filter_runs, 0);  // 75 particles at most: never over N = 100
}

TEST(Vmci, AShippedRunGivesTheReferenceChangePointsForEachSeed) {
  // The Python reference on subject1_run1 (Hand top, every third frame,
  // normalize_differences, VMCI(1).segment(..., seed=s)), run here: seed 0
  // and seed 1 differ in the resampling draws, and so do their results.
  const auto rec = readMocapTsv(sourceFile("tests/data/pick_and_place_mocap/subject1_run1.tsv"));
  const Demonstration d = makeDemonstration(rec);
  const NormalizedData n = normalizeDifferences(d.position_m, d.speed_m_s);
  VmciOptions o;
  o.seed = 0;
  const VmciResult r0 = segmentVmci(n.position, n.speed, d.t_s, o);
  EXPECT_EQ(r0.change_points, (std::vector<int>{0, 13, 48, 79, 137, 164, 204, 245}));
  o.seed = 1;
  const VmciResult r1 = segmentVmci(n.position, n.speed, d.t_s, o);
  EXPECT_EQ(r1.change_points, (std::vector<int>{0, 13, 48, 80, 138, 163, 204, 245}));
  EXPECT_GT(r0.filter_runs, 0);
}

TEST(SegmentEvidence, EqualsTheStudentTDensityComputedByHand) {
  // d = 1: sigma^2 ~ inverse-Gamma(nu/2, Gamma/2), beta | sigma^2 ~ N(0, sigma^2 D),
  // y | beta ~ N(H beta, sigma^2 I), so y ~ multivariate t with nu degrees of
  // freedom and scale S = (Gamma / nu) (I + H D H^T).
  Eigen::MatrixXd h(3, 2);
  h << 1.0, 1.0, 0.5, 1.0, 0.2, 1.0;
  const Eigen::Vector3d y(0.9, 0.4, -0.3);
  const double nu = 3.0;
  const double gamma = 0.7;
  const Eigen::Vector2d weight_std(1.5, 0.8);
  const Eigen::Matrix2d dcov = weight_std.array().square().matrix().asDiagonal();
  const Eigen::Matrix3d s = (gamma / nu) * (Eigen::Matrix3d::Identity() + h * dcov * h.transpose());
  const double l = 3.0;
  const double quad = y.dot(s.inverse() * y);
  const double by_hand = std::lgamma((nu + l) / 2.0) - std::lgamma(nu / 2.0) -
                         (l / 2.0) * std::log(nu * std::numbers::pi) -
                         0.5 * std::log(s.determinant()) -
                         ((nu + l) / 2.0) * std::log(1.0 + quad / nu);
  SegmentStatistics st = SegmentStatistics::zero(2, 1);
  for (int i = 0; i < 3; ++i) {
    st.add(h.row(i).transpose(), Eigen::VectorXd::Constant(1, y(i)));
  }
  const auto prior = RegressionPrior::make(nu, Eigen::MatrixXd::Constant(1, 1, gamma), weight_std);
  const SegmentFit fit = fitSegment(prior, st);
  EXPECT_NEAR(fit.log_evidence, by_hand, 1e-12);
  // Posterior mean of the weights: (H^T H + D^-1)^-1 H^T y.
  const Eigen::Vector2d beta = (h.transpose() * h + dcov.inverse()).inverse() * h.transpose() * y;
  EXPECT_LT((fit.weights - beta).norm(), 1e-12);
}

TEST(SegmentEvidence, AnAr1FitPrefersTheModelThatMadeTheData) {
  // y_i = 0.9 y_(i-1) in 2-D: the evidence is higher than for the same
  // samples shuffled out of that order.
  const auto prior =
      RegressionPrior::make(4.0, Eigen::MatrixXd::Identity(2, 2) * 0.01, Eigen::Vector2d(10, 10));
  std::vector<Eigen::Vector2d> ys{{1.0, -2.0}};
  for (int i = 0; i < 11; ++i) {
    ys.push_back(0.9 * ys.back());
  }
  SegmentStatistics ordered = SegmentStatistics::zero(2, 2);
  SegmentStatistics shuffled = SegmentStatistics::zero(2, 2);
  for (std::size_t i = 1; i < ys.size(); ++i) {
    ordered.add(ys[i - 1], ys[i]);
    shuffled.add(ys[(i * 5) % ys.size()], ys[i]);
  }
  EXPECT_GT(fitSegment(prior, ordered).log_evidence, fitSegment(prior, shuffled).log_evidence + 10);
}

TEST(Vmci, ABellIsAcceptedAndAValleyGetsProbabilityZero) {
  const std::vector<double> t = linspace(0.0, 1.0, 21);
  Eigen::VectorXd bell(21);
  Eigen::VectorXd valley(21);
  for (int i = 0; i < 21; ++i) {
    bell(i) = std::exp(-std::pow((t[i] - 0.5) / 0.25, 2));
    valley(i) = 1.0 - bell(i);
  }
  const auto prior = RegressionPrior::make(3.0, Eigen::MatrixXd::Constant(1, 1, 0.01),
                                           Eigen::Vector2d::Constant(std::sqrt(0.5)));
  // Centre 2 of 3 is the middle of the segment, width a quarter of it.
  const Eigen::MatrixXd h = bellDesign(t, 0, 20, 2);
  EXPECT_DOUBLE_EQ(h(10, 0), 1.0);
  EXPECT_NEAR(h(15, 0), std::exp(-1.0), 1e-12);
  EXPECT_DOUBLE_EQ(h(3, 1), 1.0);
  const double accepted = bellLogEvidence(prior, t, bell, 0, 20, 2);
  EXPECT_TRUE(std::isfinite(accepted));
  EXPECT_GT(accepted, bellLogEvidence(prior, t, bell, 0, 20, 1));  // off-centre fits worse
  EXPECT_EQ(bellLogEvidence(prior, t, valley, 0, 20, 2), -std::numeric_limits<double>::infinity());
}

TEST(VmciPreprocessing, ZeroMeanUnitDifferenceVarianceAndScaledSpeed) {
  // test/test_preprocessing.py: positions 1 3 5 6 8, speeds .2 .4 .5 .4 .2.
  Eigen::MatrixXd pos(5, 1);
  pos << 1, 3, 5, 6, 8;
  Eigen::VectorXd vel(5);
  vel << 0.2, 0.4, 0.5, 0.4, 0.2;
  const NormalizedData n = normalizeDifferences(pos, vel);
  EXPECT_NEAR(n.position.mean(), 0.0, 1e-12);
  const Eigen::VectorXd diff = n.position.col(0).tail(4) - n.position.col(0).head(4);
  EXPECT_NEAR((diff.array() - diff.mean()).square().mean(), 1.0, 1e-12);
  // Differences 2 2 1 2 (population std 0.433): max position (8 - 4.6)/0.433.
  EXPECT_NEAR(n.speed.maxCoeff(), n.position.maxCoeff(), 1e-12);
  EXPECT_NEAR(n.speed(0) / n.speed(2), 0.4, 1e-12);
}

TEST(MtUniform, DrawsWhatNumpyRandomStateDraws) {
  // numpy.random.RandomState(0).rand(), twice; RandomState(7).rand().
  MtUniform u0(0);
  EXPECT_DOUBLE_EQ(u0.next(), 0.5488135039273248);
  EXPECT_DOUBLE_EQ(u0.next(), 0.7151893663724195);
  MtUniform u7(7);
  EXPECT_DOUBLE_EQ(u7.next(), 0.07630828937395717);
}

TEST(SpeedMinima, BordersAtLowMinimaKeptApart) {
  // Three bells of 1 s at 20 Hz with dips to 0.02, plus a shallow dip inside
  // the second bell (0.6 of the peak, above 0.2) and a second low dip 0.1 s
  // after the first border (closer than 0.3 s, and higher: dropped).
  Eigen::VectorXd s(61);
  for (int i = 0; i < 61; ++i) {
    s(i) = 0.02 + std::pow(std::sin(std::numbers::pi * i / 20.0), 2);
  }
  s(30) = 0.6;  // a local minimum, but above the threshold
  s(29) = s(31) = 0.7;
  s(22) = 0.05;  // a low minimum 2 samples after the border at 20
  s(21) = s(23) = 0.1;
  const std::vector<int> cps = speedMinimaChangePoints(s, 0.05);
  EXPECT_EQ(cps, (std::vector<int>{0, 20, 40, 60}));
  SpeedMinimaOptions loose;
  loose.fraction_of_peak = 0.65;
  loose.min_duration_s = 0.05;
  EXPECT_EQ(speedMinimaChangePoints(s, 0.05, loose), (std::vector<int>{0, 20, 22, 30, 40, 60}));
}

TEST(ChangePointScore, MatchesOneToOneWithinTheTolerance) {
  // Nearest-first would pair 4 with 3 and match once; the best is 1-3, 4-6.
  const auto s = scoreChangePoints({1, 4}, {3, 6}, 3);
  EXPECT_EQ(s.matched, 2);
  const auto t = scoreChangePoints({0, 10, 11, 30}, {0, 12, 20}, 3);
  EXPECT_EQ(t.matched, 2);
  EXPECT_DOUBLE_EQ(t.precision(), 0.5);
  EXPECT_DOUBLE_EQ(t.recall(), 2.0 / 3.0);
}

}  // namespace
}  // namespace skillsynth::host::learn
