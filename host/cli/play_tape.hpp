#pragma once
// The recording `skillsynth play` streams: checked whole before the first
// sample is sent (issue 9: a bad row found mid-stream would leave the robot
// half-way through a motion), and sampled where each publication falls, at
// the file's own sample times or at a fixed --rate between them.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "play_column_plan.hpp"
#include "skillsynth/host/recording.hpp"

namespace skillsynth::cli {

/// When the k-th publication goes out and where in the file it falls.
struct PlayPublication {
  double t_rel_s = 0.0;    ///< from the first publication
  double t_local_s = 0.0;  ///< from the file's first sample, in this pass
  std::uint64_t loop = 0;  ///< passes through the file before this one
};

class PlayTape {
 public:
  /// Reads `file` and checks what play needs: readRecording's refusals
  /// (NaN, a short row, a time going back: with the line), no more joints
  /// than a setpoint carries, each angle within one turn of 0. Throws
  /// host::InputError naming the file and the line.
  [[nodiscard]] static PlayTape load(const std::string& file);

  /// The file's joint names, in column order.
  [[nodiscard]] const std::vector<std::string>& joints() const noexcept { return joints_; }
  /// Time from the first sample to the last.
  [[nodiscard]] double spanS() const noexcept { return span_s_; }

  /// The k-th publication (k from 0) at `rate_hz`, or at the file's sample
  /// times when `rate_hz` is 0. A loop lasts the span plus one mean sample
  /// interval, so the wrap keeps the file's spacing. Without `loop`, nothing
  /// after the first pass.
  [[nodiscard]] std::optional<PlayPublication> publication(std::uint64_t k, double rate_hz,
                                                           bool loop) const;

  /// The setpoint entries at `t_local_s` (clamped to the span; linear
  /// between the samples around it) into `position_rad`, one per entry of
  /// `plan`; held entries take `held_rad`.
  void positionsAt(double t_local_s, const ColumnPlan& plan, const std::vector<double>& held_rad,
                   double* position_rad) const;

 private:
  PlayTape() = default;

  host::Recording rec_;
  std::vector<std::string> joints_;
  Eigen::MatrixXd q_rad_;
  double t_first_ = 0.0;
  double span_s_ = 0.0;
  double loop_length_s_ = 0.0;
};

}  // namespace skillsynth::cli
