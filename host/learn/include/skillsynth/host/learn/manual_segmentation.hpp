#pragma once
// The manual segmentations shipped with the pick-and-place recordings
// (`<run>_manually_segmented.json`): a JSON array of
// {"start index": FRAME, "end index": FRAME, "label": NAME}, frames in the
// TSV's Frame numbers. Labels ending in `_part` mark a piece of a larger
// labelled movement. Non-RT host code.

#include <string>
#include <vector>

namespace skillsynth::host::learn {

struct LabelledSegment {
  int first_frame = 0;
  int last_frame = 0;
  std::string label;
  /// A piece of a larger movement (`..._part`), not a movement of its own.
  [[nodiscard]] bool isPart() const;
};

/// Throws InputError naming the file (and the entry) for unreadable JSON, a
/// missing key, or an end before its start.
[[nodiscard]] std::vector<LabelledSegment> readManualSegmentation(const std::string& path);

/// Every start and end frame, sorted, each once (the reference's ground truth).
[[nodiscard]] std::vector<int> manualChangeFrames(const std::vector<LabelledSegment>& segments);

/// `<dir>/<run>_manually_segmented.json` beside `<dir>/<run>.tsv`.
[[nodiscard]] std::string manualSegmentationPathFor(const std::string& tsv_path);

}  // namespace skillsynth::host::learn
