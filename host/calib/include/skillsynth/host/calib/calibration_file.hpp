#pragma once
// Files of `skillsynth calibrate`: the point-pair CSV (columns hx,hy,hz,gx,gy,gz
// in mm, in any order, other columns ignored) and the calibration YAML that
// holds M with its fit report. Non-RT host code; throws InputError on bad input.

#include <Eigen/Core>
#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

#include "skillsynth/host/calib/point_fit.hpp"

namespace skillsynth::host::calib {

struct PointPairs {
  Eigen::MatrixX3d h_mm;           ///< human fingertip positions (hand frame)
  Eigen::MatrixX3d g_mm;           ///< robot fingertip positions
  std::vector<std::size_t> lines;  ///< file line of each pair
};

/// Reads hx,hy,hz,gx,gy,gz. When `with_g` is false only hx,hy,hz are needed.
[[nodiscard]] PointPairs readPointPairs(const std::string& path, bool with_g = true);

/// Same as readPointPairs, from a stream; `name` stands for the file in messages.
[[nodiscard]] PointPairs parsePointPairs(std::istream& in, const std::string& name,
                                         bool with_g = true);

/// The calibration YAML text for a fit (M row by row, the model, residuals).
[[nodiscard]] std::string formatCalibrationYaml(const FitResult& fit,
                                                const std::string& pairs_file);

/// M from a calibration YAML written by formatCalibrationYaml.
[[nodiscard]] Eigen::Matrix4d readCalibrationYaml(const std::string& path);

/// Same as readCalibrationYaml, from the YAML text; `name` stands for the file in messages.
[[nodiscard]] Eigen::Matrix4d parseCalibrationYaml(const std::string& text,
                                                   const std::string& name);

}  // namespace skillsynth::host::calib
