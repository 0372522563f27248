#include "skillsynth/host/teleop/stillness_detector.hpp"

#include <algorithm>
#include <stdexcept>

namespace skillsynth::host::teleop {

StillnessDetector::StillnessDetector(std::size_t points, StillnessOptions options)
    : points_(points), options_(options) {
  if (points_ == 0 || options_.window_frames < 2) {
    throw std::invalid_argument("StillnessDetector: needs points and a window of 2 frames or more");
  }
}

bool StillnessDetector::add(const std::vector<std::optional<Eigen::Vector3d>>& points) {
  const bool complete =
      points.size() == points_ &&
      std::all_of(points.begin(), points.end(), [](const auto& p) { return p.has_value(); });
  if (!complete) {
    if (++gap_ > options_.max_gap_frames) {
      window_.clear();
    }
    return still();
  }
  gap_ = 0;
  std::vector<Eigen::Vector3d> frame;
  frame.reserve(points_);
  for (const auto& p : points) {
    frame.push_back(*p);
  }
  window_.push_back(std::move(frame));
  while (window_.size() > options_.window_frames) {
    window_.pop_front();
  }
  return still();
}

void StillnessDetector::reset() {
  window_.clear();
  gap_ = 0;
}

bool StillnessDetector::still() const {
  return window_.size() == options_.window_frames && spreadMm() < options_.spread_mm;
}

std::vector<Eigen::Vector3d> StillnessDetector::mean() const {
  if (window_.empty()) {
    return {};
  }
  std::vector<Eigen::Vector3d> m(points_, Eigen::Vector3d::Zero());
  for (const auto& frame : window_) {
    for (std::size_t i = 0; i < points_; ++i) {
      m[i] += frame[i];
    }
  }
  for (auto& v : m) {
    v /= static_cast<double>(window_.size());
  }
  return m;
}

double StillnessDetector::spreadMm() const {
  const std::vector<Eigen::Vector3d> m = mean();
  double spread = 0.0;
  for (const auto& frame : window_) {
    for (std::size_t i = 0; i < points_; ++i) {
      spread = std::max(spread, (frame[i] - m[i]).norm());
    }
  }
  return spread;
}

}  // namespace skillsynth::host::teleop
