#pragma once
// `prepare` on a recording file (issue 5): checks the sample rate, converts to
// rad, runs prepareTrajectory and converts back, so the output keeps the
// input's joint names and units. Problems come out as InputError naming the
// file and line.
//
// Non-RT only.

#include <string>

#include "skillsynth/host/recording.hpp"
#include "skillsynth/host/traj/prepare.hpp"

namespace skillsynth::host::traj {

/// How the comment line prepare adds to its output starts: a tape that has
/// it was prepared already (and must not be sped up a second time).
inline constexpr const char* kPreparedComment = "prepared by skillsynth prepare";

struct PreparedRecording {
  /// The recording prepare worked on: the input, or the input resampled to a
  /// uniform rate with `resample`.
  Recording input;
  bool resampled = false;
  PreparedTrajectory trajectory;
  /// The result: the input's comments plus one saying how it was made, the
  /// input's columns and units, times s_m.
  Recording output;
};

/// Runs `prepare`. `name` (usually the path) is used in messages. A
/// non-uniform sample rate is refused, naming the first sample off the grid,
/// unless `resample` is set: then the recording is linearly resampled at its
/// median interval first. Throws InputError for a non-uniform rate, a
/// recording too short (after the crop, or for the loop blend) and for
/// options out of range.
[[nodiscard]] PreparedRecording prepareRecording(const Recording& input, const std::string& name,
                                                 const PrepareOptions& options, bool resample);

/// The kicks as CSV: one row per kick with the joint's column name (so its
/// unit), the input sample and time, the output sample and time, the change
/// and the three recorded values in the column's unit (`value_after` empty
/// when the kick is the last input sample).
[[nodiscard]] std::string formatKicksCsv(const PreparedRecording& prepared);

}  // namespace skillsynth::host::traj
