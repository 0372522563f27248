#include "learn_inputs.hpp"

#include <algorithm>
#include <iostream>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/learn/manual_segmentation.hpp"

namespace skillsynth::cli {

namespace fs = std::filesystem;
namespace learn = host::learn;
using host::InputError;

std::vector<fs::path> findRecordings(const std::string& dir) {
  if (!fs::is_directory(dir)) {
    throw InputError(dir + ": not a directory");
  }
  std::vector<fs::path> runs;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".tsv") {
      runs.push_back(e.path());
    }
  }
  std::sort(runs.begin(), runs.end());
  if (runs.empty()) {
    throw InputError(dir + ": no .tsv recordings");
  }
  return runs;
}

std::vector<learn::EmbodimentTarget> loadTargets(const std::string& robots,
                                                 const std::string& config_dir) {
  std::vector<learn::EmbodimentTarget> targets;
  for (const auto& name : splitCommas(robots)) {
    targets.push_back(
        learn::loadEmbodimentTarget((fs::path(config_dir) / (name + ".yaml")).string()));
  }
  if (targets.empty()) {
    throw InputError("--robots: no robot named");
  }
  return targets;
}

LabelledRecordings readLabelledRecordings(const std::vector<fs::path>& runs, int max_segments) {
  LabelledRecordings out;
  for (const auto& path : runs) {
    const std::string stem = path.stem().string();
    const fs::path seg_path = learn::manualSegmentationPathFor(path.string());
    if (!fs::exists(seg_path)) {
      std::cerr << "skillsynth learn: " << path.string() << ": no " << seg_path.filename().string()
                << ", skipped (learn takes the manual segmentation; `skillsynth segment` and "
                   "`classify` cut and label a recording automatically)\n";
      continue;
    }
    out.recordings.emplace(stem, host::readMocapTsv(path.string()));
    int index = 0;
    for (const auto& s : learn::readManualSegmentation(seg_path.string())) {
      LearnSegment seg;
      seg.run = stem;
      seg.index = index++;
      seg.first_frame = s.first_frame;
      seg.last_frame = s.last_frame;
      seg.label = s.label;
      out.segments.push_back(seg);
    }
  }
  if (max_segments > 0 && static_cast<int>(out.segments.size()) > max_segments) {
    out.segments.resize(static_cast<std::size_t>(max_segments));
  }
  return out;
}

learn::PoseTrajectory demonstrationOf(const LabelledRecordings& inputs,
                                      const LearnSegment& segment) {
  try {
    return learn::handPoseTrajectory(inputs.recordings.at(segment.run), segment.first_frame,
                                     segment.last_frame);
  } catch (const InputError& e) {
    throw InputError(segment.run + " segment " + std::to_string(segment.index) + ": " + e.what());
  }
}

}  // namespace skillsynth::cli
