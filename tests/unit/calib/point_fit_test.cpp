// Calibration fit: a known M is recovered from noisy pairs within the noise
// level, degenerate sets are refused, the rigid model recovers R, t, s.
#include "skillsynth/host/calib/point_fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace skillsynth::host::calib {
namespace {

/// 16 pairs, as in the study: four fingertips in four postures, spread over a
/// hand-sized volume (mm).
Eigen::MatrixX3d studyLikePoints(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-60.0, 60.0);
  Eigen::MatrixX3d h(16, 3);
  for (int i = 0; i < 16; ++i) {
    h.row(i) << 100.0 + u(rng), u(rng), 0.5 * u(rng);
  }
  return h;
}

Eigen::Matrix4d knownAffine() {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  // Row-vector convention: [g 1] = [h 1] m. A rotation, anisotropic scale and
  // shear the robot's smaller hand would need, and an offset.
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  Eigen::Matrix3d a = r * Eigen::Vector3d(0.9, 1.1, 0.8).asDiagonal();
  a(0, 1) += 0.05;
  m.topLeftCorner<3, 3>() = a.transpose();
  m.block<1, 3>(3, 0) << 12.0, -30.0, 5.0;
  return m;
}

TEST(PointFit, AffineRecoversKnownMWithinTheNoiseLevel) {
  std::mt19937 rng(1);
  const double sigma_mm = 0.5;
  std::normal_distribution<double> noise(0.0, sigma_mm);
  const Eigen::Matrix4d m_true = knownAffine();
  const Eigen::MatrixX3d h = studyLikePoints(rng);
  const Eigen::MatrixX3d g_exact = applyCalibration(m_true, h);
  Eigen::MatrixX3d g = g_exact;
  for (Eigen::Index i = 0; i < g.size(); ++i) {
    g.data()[i] += noise(rng);
  }
  const FitResult fit = fitCalibration(h, g);
  ASSERT_EQ(fit.residuals_mm.size(), 16U);
  // Residual RMS of a least-squares fit: sigma * sqrt(3 (n - 4) / n) per point
  // for 3-D noise = 0.75 mm here; allow sampling spread.
  EXPECT_GT(fit.rms_mm, 0.4);
  EXPECT_LT(fit.rms_mm, 1.2);
  // The fitted map is within the noise level of the true one on the points
  // (its own error is smaller than the noise: averaging over 16 pairs).
  const Eigen::MatrixX3d predicted = applyCalibration(fit.m, h);
  const double rms_vs_truth = std::sqrt((predicted - g_exact).rowwise().squaredNorm().mean());
  EXPECT_LT(rms_vs_truth, sigma_mm * std::sqrt(3.0));
  EXPECT_DOUBLE_EQ(fit.m(3, 3), 1.0);
  EXPECT_EQ(fit.m.col(3).head<3>(), Eigen::Vector3d::Zero());
  EXPECT_GT(fit.condition_h, 1.0);
  EXPECT_TRUE(fit.warnings.empty());
}

TEST(PointFit, AffineIsExactWithoutNoise) {
  std::mt19937 rng(2);
  const Eigen::Matrix4d m_true = knownAffine();
  const Eigen::MatrixX3d h = studyLikePoints(rng);
  const FitResult fit = fitCalibration(h, applyCalibration(m_true, h));
  EXPECT_LT((fit.m - m_true).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(fit.rms_mm, 1e-9);
}

TEST(PointFit, CoplanarSetIsRefusedForAffineButFitsRigid) {
  Eigen::MatrixX3d h(8, 3);
  for (int i = 0; i < 8; ++i) {
    h.row(i) << 10.0 * i, 7.0 * (i % 3), 0.0;  // all in z = 0
  }
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = r.transpose();
  m.block<1, 3>(3, 0) << 1, 2, 3;
  const Eigen::MatrixX3d g = applyCalibration(m, h);
  try {
    (void)fitCalibration(h, g);
    FAIL() << "coplanar set accepted";
  } catch (const DegenerateSetError& e) {
    EXPECT_NE(std::string(e.what()).find("coplanar"), std::string::npos) << e.what();
  }
  FitOptions rigid;
  rigid.model = FitModel::kRigid;
  const FitResult fit = fitCalibration(h, g, rigid);
  EXPECT_LT((fit.m - m).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(PointFit, RepeatedTooFewAndCollinearSetsAreRefused) {
  std::mt19937 rng(3);
  Eigen::MatrixX3d h = studyLikePoints(rng);
  h.row(9) = h.row(4);
  try {
    (void)fitCalibration(h, h);
    FAIL() << "repeated point accepted";
  } catch (const DegenerateSetError& e) {
    EXPECT_NE(std::string(e.what()).find("pairs 5 and 10"), std::string::npos) << e.what();
    EXPECT_EQ(e.rows(), (std::vector<std::size_t>{4, 9}));
  }
  const Eigen::MatrixX3d three = studyLikePoints(rng).topRows(3);
  EXPECT_THROW((void)fitCalibration(three, three), DegenerateSetError);
  Eigen::MatrixX3d line(5, 3);
  for (int i = 0; i < 5; ++i) {
    line.row(i) << i, 2.0 * i, 3.0 * i;
  }
  FitOptions rigid;
  rigid.model = FitModel::kRigid;
  EXPECT_THROW((void)fitCalibration(line, line, rigid), DegenerateSetError);
  EXPECT_THROW((void)fitCalibration(line, line), DegenerateSetError);
}

TEST(PointFit, NearlyCoplanarSetWarns) {
  std::mt19937 rng(4);
  Eigen::MatrixX3d h = studyLikePoints(rng);
  h.col(2) *= 1e-4;  // 3 micrometres of out-of-plane spread
  const FitResult fit = fitCalibration(h, h);
  ASSERT_FALSE(fit.warnings.empty());
  EXPECT_NE(fit.warnings[0].find("nearly coplanar"), std::string::npos);
  EXPECT_GT(fit.condition_h, 1e4);
}

TEST(PointFit, RigidWithScaleRecoversRotationTranslationAndScale) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.2);
  const Eigen::MatrixX3d h = studyLikePoints(rng);
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(-0.7, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix();
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = 0.85 * r.transpose();
  m.block<1, 3>(3, 0) << -4, 8, 15;
  Eigen::MatrixX3d g = applyCalibration(m, h);
  for (Eigen::Index i = 0; i < g.size(); ++i) {
    g.data()[i] += noise(rng);
  }
  FitOptions options;
  options.model = FitModel::kRigid;
  options.with_scale = true;
  const FitResult fit = fitCalibration(h, g, options);
  EXPECT_NEAR(fit.scale, 0.85, 5e-3);
  EXPECT_LT(fit.rms_mm, 0.6);
  EXPECT_LT((fit.m.topLeftCorner<3, 3>() - m.topLeftCorner<3, 3>()).cwiseAbs().maxCoeff(), 1e-2);
  options.with_scale = false;
  const FitResult unscaled = fitCalibration(h, g, options);
  EXPECT_DOUBLE_EQ(unscaled.scale, 1.0);
  EXPECT_GT(unscaled.rms_mm, 3.0);  // a 15 % size mismatch is not a rigid map
}

}  // namespace
}  // namespace skillsynth::host::calib
