#pragma once
// `record --rate R` (issue 9): samples arriving at their own times (the
// controller's cycles, decimated, with the odd lost one) become samples on the
// exact grid t_k = k / R. Deciding by "next_t = t + 1/R" instead drifts: 500 Hz
// state kept at 30 Hz gave 29.4 Hz, since each kept sample lands up to a cycle
// late.
//
// How a grid sample between two arrivals is made depends on the signal. A
// measured or limited angle moves continuously between cycles: interpolate.
// A setpoint is piecewise constant (the value in force until the next one):
// hold the last arrival. Interpolating a setpoint split an operator's 8 deg
// kick into 4.5 + 3.5 deg whenever a grid time fell between the two cycles
// around the step, and `prepare` then saw a smaller kick than was played.
//
// Non-RT only.

#include <cstddef>
#include <vector>

namespace skillsynth::host {

class GridResampler {
 public:
  enum class Between : unsigned char {
    kInterpolate,  ///< linear between the arrivals around t_k
    kHold,         ///< the last arrival at or before t_k (zero-order hold)
  };

  /// `rate_hz` > 0: the grid; 0: every sample passes through as it came.
  explicit GridResampler(double rate_hz, Between between = Between::kInterpolate)
      : rate_hz_(rate_hz), between_(between) {}

  /// One arrival at `t_s` (strictly later than the previous; earlier or equal
  /// ones are ignored). Appends every grid sample up to `t_s` to the output.
  void add(double t_s, const std::vector<double>& values);

  [[nodiscard]] const std::vector<double>& times() const noexcept { return t_out_; }
  [[nodiscard]] const std::vector<std::vector<double>>& rows() const noexcept { return rows_; }

 private:
  double rate_hz_;
  Between between_;
  bool have_last_ = false;
  double last_t_ = 0.0;
  std::vector<double> last_;
  std::size_t next_k_ = 0;
  std::vector<double> t_out_;
  std::vector<std::vector<double>> rows_;
};

}  // namespace skillsynth::host
