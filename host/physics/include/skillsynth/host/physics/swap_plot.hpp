#pragma once
// The speed-up figure of the swap bench (`swap-bench --plot`): swaps per
// minute against the speed-up alpha, with the share of clean runs on the
// right axis, drawn by gnuplot (host/gnuplot_png.hpp). Non-RT only.

#include <string>
#include <vector>

namespace skillsynth::host::physics {

struct SpeedupPoint {
  double alpha = 1.0;
  double swaps_per_minute = 0.0;  ///< mean over the runs
  double clean_fraction = 0.0;    ///< clean runs / runs
};

/// Writes the data file and the script into `data_dir` (the script sets
/// `png_path` as its output); returns the script. Exposed for tests.
[[nodiscard]] std::string writeSpeedupPlotFiles(const std::vector<SpeedupPoint>& points,
                                                const std::string& title,
                                                const std::string& data_dir,
                                                const std::string& png_path);

/// Draws the figure to `png_path` (whole or not at all). Throws
/// std::runtime_error when gnuplot is missing or fails, std::invalid_argument
/// without points.
void plotSpeedup(const std::vector<SpeedupPoint>& points, const std::string& title,
                 const std::string& png_path);

}  // namespace skillsynth::host::physics
