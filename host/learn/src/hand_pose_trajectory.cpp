#include "skillsynth/host/learn/hand_pose_trajectory.hpp"

#include <string>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/learn/marker_frame.hpp"

namespace skillsynth::host::learn {

PoseTrajectory handPoseTrajectory(const MocapRecording& rec, int first_frame, int last_frame) {
  const int a = rec.sampleOfFrame(first_frame);
  const int b = rec.sampleOfFrame(last_frame);
  if (b <= a) {
    throw InputError(locate(rec.source, 0, "the last frame must come after the first"));
  }
  const int top = rec.marker("Hand top");
  const int left = rec.marker("Hand left");
  const int right = rec.marker("Hand right");
  const auto at = [&](int sample, int m) -> Eigen::Vector3d {
    if (rec.missing(sample, m)) {
      throw InputError(locate(rec.source, rec.lines[static_cast<std::size_t>(sample)],
                              "marker '" + rec.markers[static_cast<std::size_t>(m)] +
                                  "' missing in frame " +
                                  std::to_string(rec.frames[static_cast<std::size_t>(sample)])));
    }
    return rec.xyz_m.row(sample).segment<3>(3 * static_cast<Eigen::Index>(m)).transpose();
  };
  PoseTrajectory out;
  for (int i = a; i <= b; ++i) {
    out.t_s.push_back(rec.t_s[static_cast<std::size_t>(i)] - rec.t_s[static_cast<std::size_t>(a)]);
    out.poses.push_back(markerFrame(at(i, top), at(i, left), at(i, right)));
  }
  return out;
}

}  // namespace skillsynth::host::learn
