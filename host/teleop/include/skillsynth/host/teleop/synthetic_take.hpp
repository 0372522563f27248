#pragma once
// A synthetic mocap take for testing teleoperation without a motion-capture
// system or an operator: a hand moving and turning slowly in the mocap room,
// three base markers on its back, fingertip markers where the robot's own
// forward kinematics puts the fingertips for a smooth joint motion (so with
// the identity calibration every target is reachable and the joint motion
// is the ground truth). Written as a Qualisys TSV export (the replay source's
// input) with a DESCRIPTION saying it is synthetic. Non-RT host code.

#include <string>
#include <vector>

#include "skillsynth/host/kinematics/kinematics_config.hpp"
#include "skillsynth/host/recording.hpp"

namespace skillsynth::host::teleop {

struct SyntheticTakeOptions {
  double duration_s = 10.0;
  double rate_hz = 30.0;
  std::vector<std::string> fingers{"thumb", "index", "middle"};
};

struct SyntheticTake {
  std::string tsv;  ///< the Qualisys TSV text
  /// The same fingertips in the hand frame (mm), as a CSV of fingertip
  /// positions (marker_take.hpp, readFingertipCsv): no base markers.
  std::string fingertips_csv;
  std::vector<std::string> markers;  ///< Hand top, Hand right, Hand left, then one per finger
  Recording truth;                   ///< the joint motion (rad) the fingertips come from
};

/// Base markers: `Hand top` (origin), `Hand right` (on the x axis), `Hand
/// left` (in the x-y plane); fingertip markers are named after the fingers
/// with a capital (Thumb, Index, ...), as in the BesMan takes.
[[nodiscard]] SyntheticTake makeSyntheticTake(const kinematics::RobotKinematics& robot,
                                              const SyntheticTakeOptions& options);

}  // namespace skillsynth::host::teleop
