#pragma once
// What segmentation and classification see of a recording: one marker's
// track down-sampled to the working rate, its speed, and the Frame number of
// every kept sample (so results can be given in the file's frame numbers, as
// the manual segmentations are). Non-RT host code.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "skillsynth/host/mocap_tsv.hpp"

namespace skillsynth::host::learn {

/// Every third frame of the 60 Hz recordings: the 20 Hz of the vMCI reference
/// (dfki-ric/vMCI_segmentation, examples/pnp_segmentation.py, `[::3]`).
inline constexpr int kDefaultDownsampleStep = 3;

struct DemonstrationOptions {
  std::string marker = "Hand top";  ///< the reference segments the Hand top marker
  int step = kDefaultDownsampleStep;
  int max_gap_samples = 0;  ///< missing samples to interpolate (file rate); 0: refuse any
};

struct Demonstration {
  std::string source;
  std::string marker;
  std::vector<int> frames;     ///< Frame number of each kept sample
  std::vector<double> t_s;     ///< Time column of each kept sample
  Eigen::MatrixXd position_m;  ///< kept samples x 3
  Eigen::VectorXd speed_m_s;   ///< |p_i - p_(i-1)| / dt, 0 at the first sample

  [[nodiscard]] Eigen::Index size() const { return position_m.rows(); }
  /// Sample period (s) of the kept samples, from the first two times.
  [[nodiscard]] double periodS() const;
};

/// Rows 0, step, 2 step, ... of `samples`.
[[nodiscard]] Eigen::MatrixXd downsample(const Eigen::MatrixXd& samples, int step);

/// Speed of a track (rows = samples): 0 first, then |p_i - p_(i-1)| / period_s.
[[nodiscard]] Eigen::VectorXd trackSpeed(const Eigen::MatrixXd& positions, double period_s);

/// The demonstration of `recording` (throws InputError for a missing marker,
/// an unfilled gap, fewer than 3 kept samples or times that do not increase).
[[nodiscard]] Demonstration makeDemonstration(const MocapRecording& recording,
                                              const DemonstrationOptions& options = {});

}  // namespace skillsynth::host::learn
