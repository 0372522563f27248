#pragma once
// The calibration map from human fingertip positions (H, hand frame) to robot
// fingertip positions (G, robot hand frame), row-vector convention of the
// study: [g 1] = [h 1] M, i.e. H M = G with homogeneous rows, M 4x4.
//  - affine: M = pinv(H) G, solved by complete orthogonal decomposition (the
//    normal equations would square the condition number);
//  - rigid: rotation + translation (+ optional uniform scale), Umeyama's
//    closed form, for sets too flat or too small for the 12-parameter fit.
// Positions in millimetres. Non-RT host code; any thread.

#include <Eigen/Core>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace skillsynth::host::calib {

enum class FitModel { kAffine, kRigid };

/// A point set the requested model cannot be fitted to (repeated, coplanar,
/// collinear, rank < 4, too few). rows() are the 0-based offending rows, when
/// particular rows are to blame.
class DegenerateSetError : public std::invalid_argument {
 public:
  DegenerateSetError(const std::string& what, std::vector<std::size_t> rows)
      : std::invalid_argument(what), rows_(std::move(rows)) {}
  [[nodiscard]] const std::vector<std::size_t>& rows() const { return rows_; }

 private:
  std::vector<std::size_t> rows_;
};

struct FitOptions {
  FitModel model = FitModel::kAffine;
  bool with_scale = false;  ///< rigid only: also fit a uniform scale
  /// Out-of-plane spread of H (smallest over largest singular value of the
  /// centred points) below which the set is refused as coplanar (affine) ...
  double coplanar_ratio = 1e-6;
  /// ... and below which a warning suggests the rigid model.
  double warn_ratio = 1e-2;
};

struct FitResult {
  FitModel model = FitModel::kAffine;
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();  ///< [g 1] = [h 1] m
  double scale = 1.0;                               ///< rigid with scale: the fitted scale
  std::vector<double> residuals_mm;                 ///< |[h 1] m - [g 1]| per pair
  double rms_mm = 0.0;
  double max_mm = 0.0;
  double condition_h = 0.0;  ///< 2-norm condition number of homogeneous H (mm)
  double planarity = 0.0;    ///< smallest / largest singular value of the centred H
  std::vector<std::string> warnings;
};

/// Fits M to n pairs (rows of h_mm and g_mm). Throws DegenerateSetError for a
/// set the model cannot determine and std::invalid_argument for size mismatch.
[[nodiscard]] FitResult fitCalibration(const Eigen::MatrixX3d& h_mm, const Eigen::MatrixX3d& g_mm,
                                       const FitOptions& options = {});

/// Applies M to points: rows [h 1] M, dropping the homogeneous coordinate
/// (divided out if M is not affine in its last column).
[[nodiscard]] Eigen::MatrixX3d applyCalibration(const Eigen::Matrix4d& m,
                                                const Eigen::MatrixX3d& h_mm);

[[nodiscard]] const char* modelName(FitModel model);

}  // namespace skillsynth::host::calib
