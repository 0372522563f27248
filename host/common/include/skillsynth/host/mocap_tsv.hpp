#pragma once
// Qualisys motion-capture TSV files (the BesMan pick-and-place recordings):
// `KEY<TAB>value` header lines (NO_OF_FRAMES, FREQUENCY, MARKER_NAMES, ...),
// then a row `Frame<TAB>Time<TAB><marker> X<TAB><marker> Y<TAB><marker> Z...`
// and one row per frame, positions in mm. Markers are found by name, since
// their order differs between recordings. A marker the cameras lost in a
// frame is exported as `null` or an empty field (QTM's TSV export), or as
// 0.000 0.000 0.000 (older QTM exports): such a sample is marked missing and
// its position is NaN, never a real zero; callers fill or refuse it
// (markerTrack). Read by the learning pipeline (segmentation, embodiment) and
// by teleop's replay source. Non-RT host code.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace skillsynth::host {

struct MocapRecording {
  std::string source;
  double frequency_hz = 0.0;
  std::vector<std::string> markers;
  std::vector<int> frames;  ///< the Frame column
  std::vector<double> t_s;  ///< the Time column
  Eigen::MatrixXd xyz_m;    ///< samples x (3 markers), metres; NaN where missing
  Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic> missing;  ///< samples x markers
  std::vector<std::size_t> lines;                              ///< file line of each sample

  /// Index of a marker; throws InputError naming the file when absent.
  [[nodiscard]] int marker(const std::string& name) const;
  /// Sample index of a Frame value; throws InputError when absent.
  [[nodiscard]] int sampleOfFrame(int frame) const;
};

/// Throws InputError ("file:line: what") for a missing file, no marker header,
/// a row with the wrong field count, a field that is not a number, a marker
/// with only some of X, Y, Z missing, or Frame numbers that do not increase.
[[nodiscard]] MocapRecording readMocapTsv(const std::string& path);

/// One marker's positions (samples x 3, metres). Gaps of missing samples up
/// to `max_gap_samples` long between two seen samples are filled by linear
/// interpolation; a longer gap, or one at the start or end, throws InputError
/// naming the file line of its first missing sample and the marker.
[[nodiscard]] Eigen::MatrixXd markerTrack(const MocapRecording& recording, const std::string& name,
                                          int max_gap_samples = 0);

}  // namespace skillsynth::host
