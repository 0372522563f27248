#include "skillsynth/host/learn/segment_features.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/learn/manual_segmentation.hpp"
#include "skillsynth/host/learn/marker_frame.hpp"

namespace skillsynth::host::learn {

namespace fs = std::filesystem;

Eigen::MatrixXd bodyFrameTrack(const MocapRecording& rec, const SegmentFeatureOptions& o) {
  return inBodyFrame(markerTrack(rec, o.marker, o.max_gap_samples),
                     markerTrack(rec, "Back top", o.max_gap_samples),
                     markerTrack(rec, "Back left", o.max_gap_samples),
                     markerTrack(rec, "Back right", o.max_gap_samples));
}

Eigen::VectorXd resampleSegment(const Eigen::MatrixXd& track, int first, int last, int samples) {
  const Eigen::Index dims = track.cols();
  Eigen::VectorXd out(samples * dims);
  for (int k = 0; k < samples; ++k) {
    const double at = first + (last - first) * (samples > 1 ? k / (samples - 1.0) : 0.0);
    const auto i = std::min(static_cast<int>(std::floor(at)), std::max(first, last - 1));
    const double f = at - i;
    const int j = std::min(i + 1, last);
    out.segment(k * dims, dims) = ((1.0 - f) * track.row(i) + f * track.row(j)).transpose();
  }
  return out;
}

Eigen::VectorXd segmentFeatures(const MocapRecording& rec, const Eigen::MatrixXd& body_track,
                                int first_frame, int last_frame, int samples) {
  const int a = rec.sampleOfFrame(first_frame);
  const int b = rec.sampleOfFrame(last_frame);
  if (b <= a) {
    throw InputError(locate(rec.source, 0,
                            "segment " + std::to_string(first_frame) + ".." +
                                std::to_string(last_frame) + ": the end must follow the start"));
  }
  return resampleSegment(body_track, a, b, samples);
}

std::vector<LabelledExample> loadLabelledExamples(const std::vector<std::string>& inputs,
                                                  const SegmentFeatureOptions& o,
                                                  bool include_parts) {
  std::vector<std::string> files;
  for (const auto& in : inputs) {
    if (fs::is_directory(in)) {
      std::vector<std::string> found;
      for (const auto& e : fs::directory_iterator(in)) {
        if (e.path().extension() == ".tsv" &&
            fs::exists(manualSegmentationPathFor(e.path().string()))) {
          found.push_back(e.path().string());
        }
      }
      std::sort(found.begin(), found.end());
      if (found.empty()) {
        throw InputError(in + ": no .tsv recording with a <run>_manually_segmented.json");
      }
      files.insert(files.end(), found.begin(), found.end());
    } else {
      files.push_back(in);
    }
  }
  std::vector<LabelledExample> out;
  for (const auto& file : files) {
    const MocapRecording rec = readMocapTsv(file);
    const Eigen::MatrixXd track = bodyFrameTrack(rec, o);
    for (const LabelledSegment& s : readManualSegmentation(manualSegmentationPathFor(file))) {
      if (s.isPart() && !include_parts) {
        continue;
      }
      LabelledExample e;
      e.source = file;
      e.first_frame = s.first_frame;
      e.last_frame = s.last_frame;
      e.label = s.label;
      e.features = segmentFeatures(rec, track, s.first_frame, s.last_frame, o.samples);
      out.push_back(std::move(e));
    }
  }
  return out;
}

}  // namespace skillsynth::host::learn
