#pragma once
// `record --rate R` (issue 9): samples arriving at their own times (the
// controller's cycles, decimated, with the odd lost one) become samples on the
// exact grid t_k = k / R, each linearly interpolated between the two arrivals
// around it. Deciding by "next_t = t + 1/R" instead drifts: 500 Hz state kept
// at 30 Hz gave 29.4 Hz, since each kept sample lands up to a cycle late.
//
// Non-RT only.

#include <cstddef>
#include <vector>

namespace skillsynth::host {

class GridResampler {
 public:
  /// `rate_hz` > 0: the grid; 0: every sample passes through as it came.
  explicit GridResampler(double rate_hz) : rate_hz_(rate_hz) {}

  /// One arrival at `t_s` (strictly later than the previous; earlier or equal
  /// ones are ignored). Appends every grid sample up to `t_s` to the output.
  void add(double t_s, const std::vector<double>& values);

  [[nodiscard]] const std::vector<double>& times() const noexcept { return t_out_; }
  [[nodiscard]] const std::vector<std::vector<double>>& rows() const noexcept { return rows_; }

 private:
  double rate_hz_;
  bool have_last_ = false;
  double last_t_ = 0.0;
  std::vector<double> last_;
  std::size_t next_k_ = 0;
  std::vector<double> t_out_;
  std::vector<std::vector<double>> rows_;
};

}  // namespace skillsynth::host
