#include "skillsynth/host/calib/point_fit.hpp"

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <sstream>

namespace skillsynth::host::calib {
namespace {

Eigen::MatrixXd homogeneous(const Eigen::MatrixX3d& p) {
  Eigen::MatrixXd h(p.rows(), 4);
  h.leftCols<3>() = p;
  h.col(3).setOnes();
  return h;
}

/// Refuses exactly repeated H points: a copy-pasted row carries no
/// information and usually means the wrong posture was logged.
void checkRepeated(const Eigen::MatrixX3d& h_mm) {
  const double size = std::max(1.0, h_mm.cwiseAbs().maxCoeff());
  for (Eigen::Index i = 0; i < h_mm.rows(); ++i) {
    for (Eigen::Index j = i + 1; j < h_mm.rows(); ++j) {
      if ((h_mm.row(i) - h_mm.row(j)).norm() <= 1e-9 * size) {
        std::ostringstream msg;
        msg << "repeated point: pairs " << i + 1 << " and " << j + 1
            << " have the same human position";
        throw DegenerateSetError(msg.str(),
                                 {static_cast<std::size_t>(i), static_cast<std::size_t>(j)});
      }
    }
  }
}

}  // namespace

const char* modelName(FitModel model) {
  return model == FitModel::kAffine ? "affine" : "rigid";
}

Eigen::MatrixX3d applyCalibration(const Eigen::Matrix4d& m, const Eigen::MatrixX3d& h_mm) {
  const Eigen::MatrixXd g = homogeneous(h_mm) * m;
  Eigen::MatrixX3d out = g.leftCols<3>();
  for (Eigen::Index i = 0; i < out.rows(); ++i) {
    if (g(i, 3) != 1.0 && g(i, 3) != 0.0) {
      out.row(i) /= g(i, 3);
    }
  }
  return out;
}

FitResult fitCalibration(const Eigen::MatrixX3d& h_mm, const Eigen::MatrixX3d& g_mm,
                         const FitOptions& options) {
  if (h_mm.rows() != g_mm.rows()) {
    throw std::invalid_argument("calibration: H and G have different numbers of points");
  }
  const Eigen::Index n = h_mm.rows();
  const Eigen::Index needed = options.model == FitModel::kAffine ? 4 : 3;
  if (n < needed) {
    throw DegenerateSetError("calibration: the " + std::string(modelName(options.model)) +
                                 " model needs at least " + std::to_string(needed) +
                                 " point pairs, got " + std::to_string(n),
                             {});
  }
  if (!h_mm.allFinite() || !g_mm.allFinite()) {
    throw std::invalid_argument("calibration: non-finite coordinates");
  }
  checkRepeated(h_mm);

  FitResult result;
  result.model = options.model;
  const Eigen::MatrixXd h = homogeneous(h_mm);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd_h(h);
  const Eigen::VectorXd& sv = svd_h.singularValues();
  result.condition_h = sv(sv.size() - 1) > 0.0 ? sv(0) / sv(sv.size() - 1) : INFINITY;

  const Eigen::RowVector3d centroid = h_mm.colwise().mean();
  const Eigen::MatrixX3d centred = h_mm.rowwise() - centroid;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd_c(centred);
  const Eigen::Vector3d spread = svd_c.singularValues();
  result.planarity = spread(0) > 0.0 ? spread(2) / spread(0) : 0.0;
  const double collinearity = spread(0) > 0.0 ? spread(1) / spread(0) : 0.0;

  if (options.model == FitModel::kAffine) {
    if (result.planarity < options.coplanar_ratio) {
      std::ostringstream msg;
      msg << "calibration: the " << n
          << " human points are coplanar (rank of H < 4: out-of-plane spread "
          << spread(2) / std::sqrt(static_cast<double>(n)) << " mm RMS), so the affine M is "
          << "undetermined; add postures off that plane or use --model rigid";
      throw DegenerateSetError(msg.str(), {});
    }
    if (result.planarity < options.warn_ratio) {
      std::ostringstream msg;
      msg << "H is nearly coplanar (spread ratio " << result.planarity << ", cond(H) "
          << result.condition_h
          << "): M is poorly determined off that plane; consider --model rigid";
      result.warnings.push_back(msg.str());
    }
    // Minimum-norm least squares, i.e. pinv(H) G, without forming H^T H.
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(h);
    result.m = cod.solve(homogeneous(g_mm));
    // The homogeneous column of G is ones, so the last column of M is (0,0,0,1)
    // up to rounding; make it exact.
    result.m.col(3) << 0.0, 0.0, 0.0, 1.0;
  } else {
    if (collinearity < options.coplanar_ratio) {
      throw DegenerateSetError(
          "calibration: the human points are collinear, so the rotation is undetermined", {});
    }
    // Eigen's umeyama works on column vectors: g = T h; our M is T^T.
    const Eigen::Matrix4d t =
        Eigen::umeyama(h_mm.transpose().eval(), g_mm.transpose().eval(), options.with_scale);
    result.m = t.transpose();
    result.scale = t.block<3, 3>(0, 0).col(0).norm();
  }

  const Eigen::MatrixX3d predicted = applyCalibration(result.m, h_mm);
  result.residuals_mm.resize(static_cast<std::size_t>(n));
  double sum2 = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double r = (predicted.row(i) - g_mm.row(i)).norm();
    result.residuals_mm[static_cast<std::size_t>(i)] = r;
    sum2 += r * r;
    result.max_mm = std::max(result.max_mm, r);
  }
  result.rms_mm = std::sqrt(sum2 / static_cast<double>(n));
  if (options.model == FitModel::kAffine && n == 4) {
    result.warnings.push_back(
        "4 pairs determine the affine M exactly: the residuals are 0 and say "
        "nothing about the fit; use more pairs (the study uses 16)");
  }
  return result;
}

}  // namespace skillsynth::host::calib
