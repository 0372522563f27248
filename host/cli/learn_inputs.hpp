#pragma once
// What `skillsynth learn` reads before the first mapping: the recordings of
// the demonstration folder, the manual segmentation beside each, and the
// robot descriptions. Each step throws host::InputError naming the folder,
// the file or the option, so bad input ends the command before any work.

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "learn_options.hpp"
#include "skillsynth/host/learn/embodiment_target.hpp"
#include "skillsynth/host/learn/hand_pose_trajectory.hpp"
#include "skillsynth/host/mocap_tsv.hpp"

namespace skillsynth::cli {

/// One labelled segment of a recording: frames first..last of run `run`.
struct LearnSegment {
  std::string run;  ///< the recording's file stem
  int index = 0;    ///< its place in the run's segmentation, from 0
  int first_frame = 0;
  int last_frame = 0;
  std::string label;
};

/// The .tsv recordings in `dir`, in name order. Throws: not a directory, none there.
[[nodiscard]] std::vector<std::filesystem::path> findRecordings(const std::string& dir);

/// config_dir/<name>.yaml of every name in `robots` (comma-separated).
/// Throws: a description's own errors, or no name at all.
[[nodiscard]] std::vector<host::learn::EmbodimentTarget> loadTargets(const std::string& robots,
                                                                     const std::string& config_dir);

struct LabelledRecordings {
  std::map<std::string, host::MocapRecording> recordings;  ///< by run (file stem)
  std::vector<LearnSegment> segments;                      ///< runs in order, then segments
};

/// Reads each run that has a manual segmentation beside it (a run without
/// one is skipped with a line on standard error) and its segments; with
/// `max_segments` > 0 only the first that many segments are kept.
[[nodiscard]] LabelledRecordings readLabelledRecordings(
    const std::vector<std::filesystem::path>& runs, int max_segments);

/// The hand's pose trajectory over `segment`; a bad segment's error names
/// its run and index.
[[nodiscard]] host::learn::PoseTrajectory demonstrationOf(const LabelledRecordings& inputs,
                                                          const LearnSegment& segment);

}  // namespace skillsynth::cli
