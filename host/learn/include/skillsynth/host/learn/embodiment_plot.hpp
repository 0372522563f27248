#pragma once
// Figures of embodiment mappings in a robot's workspace (robot base frame,
// m), drawn by gnuplot (gnuplot_png.hpp):
// - one mapping (`embody --plot`): the mapped demonstration path, the tool
//   path the joint trajectory gives, the arm (its DH frame origins joined) at
//   the first and last configuration, in 3-D and from above; and the joint
//   angles over time with their limits;
// - all mappings onto one robot (`learn --plot`): every transferred segment's
//   tool path (green) and every failed segment's mapped path (red), with the
//   arm in its neutral posture for scale, in 3-D and from above.
// Non-RT only (spawns gnuplot).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "skillsynth/host/learn/embodiment.hpp"
#include "skillsynth/host/learn/embodiment_target.hpp"

namespace skillsynth::host::learn {

/// The plot script for one mapping (data files go to `data_dir`), exposed for tests.
[[nodiscard]] std::string writeEmbodimentPlotFiles(const EmbodimentResult& result,
                                                   const EmbodimentTarget& target,
                                                   const std::string& title,
                                                   const std::string& data_dir,
                                                   const std::string& png_output);

/// Draws one mapping to `png_path` (atomically); throws std::runtime_error
/// when gnuplot is missing or fails.
void plotEmbodiment(const EmbodimentResult& result, const EmbodimentTarget& target,
                    const std::string& title, const std::string& png_path);

/// One segment's path in a workspace figure (samples x 3, m).
struct WorkspacePath {
  Eigen::MatrixXd path_m;
  bool transferred = false;
};

/// The plot script for all paths on one robot, exposed for tests.
[[nodiscard]] std::string writeWorkspacePlotFiles(const EmbodimentTarget& target,
                                                  const std::vector<WorkspacePath>& paths,
                                                  const std::string& title,
                                                  const std::string& data_dir,
                                                  const std::string& png_output);

/// Draws the workspace figure to `png_path` (atomically); throws
/// std::runtime_error when gnuplot is missing or fails.
void plotWorkspace(const EmbodimentTarget& target, const std::vector<WorkspacePath>& paths,
                   const std::string& title, const std::string& png_path);

}  // namespace skillsynth::host::learn
