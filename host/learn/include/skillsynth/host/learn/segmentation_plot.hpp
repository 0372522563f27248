#pragma once
// `segment --plot`: the marker's speed and positions over time with the
// detected borders (solid red) and, when given, the manual ones (dashed
// green), drawn by gnuplot (gnuplot_png.hpp). Non-RT only.

#include <string>
#include <vector>

#include "skillsynth/host/learn/demonstration.hpp"
#include "skillsynth/host/learn/demonstration_segmentation.hpp"

namespace skillsynth::host::learn {

/// The gnuplot script (data files go to `data_dir`), exposed for tests.
[[nodiscard]] std::string writeSegmentationPlotFiles(const Demonstration& demonstration,
                                                     const Segmentation& segmentation,
                                                     const std::vector<int>& manual_samples,
                                                     const std::string& title,
                                                     const std::string& data_dir,
                                                     const std::string& png_output);

/// Draws the figure to `png_path` (atomically); throws std::runtime_error
/// when gnuplot is missing or fails.
void plotSegmentation(const Demonstration& demonstration, const Segmentation& segmentation,
                      const std::vector<int>& manual_samples, const std::string& title,
                      const std::string& png_path);

}  // namespace skillsynth::host::learn
