#pragma once
// When is the operator's hand still? The calibration session averages a
// posture's fingertips only over a hold: a window of the last N complete
// frames (every fingertip seen) in which each fingertip stays within X mm of
// the window's mean. A frame with a fingertip missing (occluded) does not
// enter the window; more than `max_gap_frames` such frames in a row empty it,
// so a hold is never averaged across a long occlusion the hand may have moved
// in. Non-RT host code.

#include <Eigen/Core>
#include <cstddef>
#include <deque>
#include <optional>
#include <vector>

namespace skillsynth::host::teleop {

struct StillnessOptions {
  std::size_t window_frames = 30;  ///< N: one second at 30 Hz
  double spread_mm = 3.0;          ///< X: largest distance of a sample from the window mean
  std::size_t max_gap_frames = 10;
};

class StillnessDetector {
 public:
  /// `points`: fingertips per frame. Throws std::invalid_argument for 0
  /// points or a window below 2 frames.
  StillnessDetector(std::size_t points, StillnessOptions options);

  /// One frame: `points[i]` nullopt when fingertip i is missing. Returns
  /// true when the window is full and still after it.
  bool add(const std::vector<std::optional<Eigen::Vector3d>>& points);
  void reset();

  [[nodiscard]] bool still() const;
  /// Frames in the window now (0..window_frames).
  [[nodiscard]] std::size_t frames() const noexcept { return window_.size(); }
  /// The largest distance of any sample in the window from its fingertip's
  /// window mean (mm); 0 for an empty window.
  [[nodiscard]] double spreadMm() const;
  /// Each fingertip's mean over the window (empty for an empty window).
  [[nodiscard]] std::vector<Eigen::Vector3d> mean() const;
  /// Frames with a missing fingertip in a row now.
  [[nodiscard]] std::size_t gap() const noexcept { return gap_; }
  [[nodiscard]] const StillnessOptions& options() const noexcept { return options_; }

 private:
  std::size_t points_;
  StillnessOptions options_;
  std::deque<std::vector<Eigen::Vector3d>> window_;
  std::size_t gap_ = 0;
};

}  // namespace skillsynth::host::teleop
