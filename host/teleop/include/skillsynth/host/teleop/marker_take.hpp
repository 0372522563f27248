#pragma once
// A recorded mocap take as the replay source streams it: per frame the frame
// number, the capture time and every marker's position (mm, NaN when the
// cameras lost it). Read from a Qualisys TSV export (the project's reader,
// host/mocap_tsv.hpp) or from a CSV of fingertip positions; marker ids are
// the 1-based order of MARKER_NAMES (or of the CSV's columns), as the
// labels' order in QTM's 3D parameters. Non-RT host code.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "skillsynth/host/teleop/marker_packet.hpp"

namespace skillsynth::host::teleop {

struct MarkerTake {
  std::string source;
  double frequency_hz = 0.0;
  std::vector<std::string> names;  ///< marker id i+1 is names[i]
  std::vector<std::uint32_t> frames;
  std::vector<double> t_s;
  Eigen::MatrixXd xyz_mm;  ///< frames x (3 markers), NaN where missing

  [[nodiscard]] std::size_t frameCount() const { return frames.size(); }
  /// The packet of frame index `k` (capture time set by the caller).
  [[nodiscard]] MarkerPacket packetOf(std::size_t k) const;
};

/// Reads a take: a CSV of fingertip positions when `path` ends in `.csv`
/// (readFingertipCsv), else a Qualisys TSV. Throws InputError ("file:line:
/// what") on bad input.
[[nodiscard]] MarkerTake readMarkerTake(const std::string& path);

/// A CSV of marker (fingertip) positions: `#` comment lines, a header `t`
/// (seconds, strictly increasing), optionally `frame` (increasing frame
/// numbers; default 1, 2, ...), then `NAME_x_mm,NAME_y_mm,NAME_z_mm` per
/// marker (ids in that order); an empty cell or `nan` is a marker the
/// cameras lost. Positions in the mocap room with the base markers among
/// them, or in the hand frame already (teleop `--base none`). The rate is
/// the median interval's. Throws InputError naming file, line and column.
[[nodiscard]] MarkerTake readFingertipCsv(const std::string& path);

/// The id of `token` in `names`: a number is an id as it is (1..size), a
/// name is looked up. Throws InputError naming `field` when neither fits.
[[nodiscard]] std::uint32_t markerIdOf(const std::string& token,
                                       const std::vector<std::string>& names,
                                       const std::string& field);

}  // namespace skillsynth::host::teleop
