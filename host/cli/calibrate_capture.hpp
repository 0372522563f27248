#pragma once
// `skillsynth calibrate --capture -o calib.yaml`: the calibration session on
// the live mocap stream (calibrate_capture.cpp).

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "marker_options.hpp"
#include "skillsynth/host/calib/point_fit.hpp"
#include "skillsynth/host/teleop/stillness_detector.hpp"

namespace skillsynth::cli {

struct CaptureOptions {
  MarkerOptions markers;
  std::string description = "config/gifu_hand.yaml";
  std::string postures;  ///< empty: the built-in Gifu Hand postures
  std::string pairs_out;
  bool auto_start = false;
  bool no_robot = false;
  bool enable = false;
  std::string robot;
  std::uint32_t domain = 0;
  std::string security;
  double wait_s = 5.0;
  double timeout_s = 30.0;
  double settle_s = 1.0;
  double speed_rad_s = 0.8;
  double max_residual_mm = 10.0;
  host::teleop::StillnessOptions still;
};

/// Adds the capture-only options to `calibrate`; --capture itself, -o,
/// --model, --scale and --json are calibrate's.
void addCaptureOptions(CLI::App& sub, CaptureOptions& o);

/// Runs the session; `fit` from --model/--scale, `output` the calibration
/// YAML. Returns the exit status.
int runCapture(const CaptureOptions& o, const host::calib::FitOptions& fit,
               const std::string& output, bool json);

}  // namespace skillsynth::cli
