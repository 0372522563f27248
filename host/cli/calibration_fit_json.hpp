#pragma once
// The fitted map M as `calibrate --json` reports it, shared by the fit from a
// pairs file and the live capture session (each adds its own fields).

#include <nlohmann/json.hpp>

#include "skillsynth/host/calib/point_fit.hpp"

namespace skillsynth::cli {

/// model, m (4 rows of 4), scale, points, residuals_mm, rms_mm, max_mm.
inline nlohmann::json calibrationFitJson(const host::calib::FitResult& fit) {
  nlohmann::json j;
  j["model"] = host::calib::modelName(fit.model);
  j["m"] = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    j["m"].push_back({fit.m(r, 0), fit.m(r, 1), fit.m(r, 2), fit.m(r, 3)});
  }
  j["scale"] = fit.scale;
  j["points"] = fit.residuals_mm.size();
  j["residuals_mm"] = fit.residuals_mm;
  j["rms_mm"] = fit.rms_mm;
  j["max_mm"] = fit.max_mm;
  return j;
}

}  // namespace skillsynth::cli
