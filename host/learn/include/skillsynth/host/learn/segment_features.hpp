#pragma once
// What 1-NN compares of a movement: one marker's track in the body frame
// (marker_frame.hpp, from Back top/left/right), linearly interpolated to a
// fixed number of samples over the segment and flattened (x1 y1 z1 x2 ...),
// so that segments of any length and any subject's posture compare by
// Euclidean distance. Non-RT host code.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "skillsynth/host/mocap_tsv.hpp"

namespace skillsynth::host::learn {

/// Samples per segment: enough for the shape of a reaching movement
/// (1-2 s), few enough that the 1-NN distance is cheap.
inline constexpr int kDefaultFeatureSamples = 20;

struct SegmentFeatureOptions {
  std::string marker = "Hand top";
  int samples = kDefaultFeatureSamples;
  int max_gap_samples = 0;  ///< as DemonstrationOptions
};

/// The marker's track in the body frame of each sample (samples x 3, m).
[[nodiscard]] Eigen::MatrixXd bodyFrameTrack(const MocapRecording& recording,
                                             const SegmentFeatureOptions& options);

/// Rows first..last of `track` interpolated to `samples` rows, flattened.
[[nodiscard]] Eigen::VectorXd resampleSegment(const Eigen::MatrixXd& track, int first, int last,
                                              int samples);

struct LabelledExample {
  std::string source;  ///< the recording
  int first_frame = 0;
  int last_frame = 0;
  std::string label;
  Eigen::VectorXd features;
};

/// The features of frames [first_frame, last_frame] of a recording (throws
/// InputError naming the file for frames it does not have).
[[nodiscard]] Eigen::VectorXd segmentFeatures(const MocapRecording& recording,
                                              const Eigen::MatrixXd& body_track, int first_frame,
                                              int last_frame, int samples);

/// The labelled movements of every recording given (a `.tsv` file, or a
/// folder whose `.tsv` files have a manual segmentation beside them), from
/// their `<run>_manually_segmented.json`; `_part` pieces only when asked.
[[nodiscard]] std::vector<LabelledExample> loadLabelledExamples(
    const std::vector<std::string>& files_or_dirs, const SegmentFeatureOptions& options,
    bool include_parts = false);

}  // namespace skillsynth::host::learn
