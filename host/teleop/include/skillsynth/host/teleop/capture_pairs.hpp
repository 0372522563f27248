#pragma once
// The calibration session's result before the fit: per posture, each
// fingertip's averaged hold in the operator's hand frame (h) beside the
// robot's fingertip from forward kinematics of the commanded posture (g),
// assembled into the point pairs `calibrate` fits (H M = G) and written in
// the pair CSV `calibrate --pairs` reads (hx,hy,hz,gx,gy,gz, mm; the other
// columns say where each pair came from). Non-RT host code.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "skillsynth/host/calib/calibration_file.hpp"

namespace skillsynth::host::teleop {

struct CapturedPosture {
  std::string name;
  std::vector<Eigen::Vector3d> h_mm;  ///< per finger: the operator's fingertip (hand frame)
  std::vector<Eigen::Vector3d> g_mm;  ///< per finger: the robot's fingertip (FK)
  std::size_t frames = 0;             ///< frames averaged
  double spread_mm = 0.0;             ///< the hold's spread (stillness_detector.hpp)
};

struct CapturePairs {
  calib::PointPairs pairs;          ///< posture-major: posture 0's fingers, then posture 1's ...
  std::vector<std::string> labels;  ///< "posture/finger" of each pair
};

/// Throws std::invalid_argument when a posture's h, g and `fingers` differ in size.
[[nodiscard]] CapturePairs assemblePairs(const std::vector<CapturedPosture>& postures,
                                         const std::vector<std::string>& fingers);

/// The pair CSV: `#` comments naming postures and fingers, then
/// `posture,finger,hx,hy,hz,gx,gy,gz,frames,spread_mm` (posture and finger
/// 1-based numbers), one row per pair in assemblePairs' order.
[[nodiscard]] std::string formatPairsCsv(const std::vector<CapturedPosture>& postures,
                                         const std::vector<std::string>& fingers);

}  // namespace skillsynth::host::teleop
