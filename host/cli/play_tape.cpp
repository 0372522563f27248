#include "play_tape.hpp"

#include <algorithm>
#include <cmath>

#include "skillsynth/hal/joint_types.hpp"
#include "skillsynth/host/input_error.hpp"

namespace skillsynth::cli {

PlayTape PlayTape::load(const std::string& file) {
  PlayTape tape;
  tape.rec_ = host::readRecording(file);
  const host::Recording& rec = tape.rec_;
  if (rec.jointCount() > hal::kMaxJoints) {
    throw host::InputError(host::locate(
        file, 0,
        std::to_string(rec.jointCount()) + " joints, at most " + std::to_string(hal::kMaxJoints)));
  }
  for (const std::string& c : rec.columns) {
    tape.joints_.push_back(host::jointName(c));
  }
  // readRecording refused a malformed file with its line; here the values
  // play needs: each angle in one turn.
  tape.q_rad_ = host::valuesRad(rec);
  const Eigen::MatrixXd& q_rad = tape.q_rad_;
  for (Eigen::Index i = 0; i < q_rad.rows(); ++i) {
    for (Eigen::Index j = 0; j < q_rad.cols(); ++j) {
      if (std::abs(q_rad(i, j)) > 2.0 * M_PI) {
        throw host::InputError(host::locate(
            file, rec.sample_lines.empty() ? 0 : rec.sample_lines[static_cast<std::size_t>(i)],
            "column '" + rec.columns[static_cast<std::size_t>(j)] +
                "': more than one turn from 0; is the unit right?"));
      }
    }
  }
  const std::size_t rows = rec.sampleCount();
  tape.t_first_ = rec.t_s.front();
  tape.span_s_ = rec.t_s.back() - tape.t_first_;
  const double mean_dt_s = rows > 1 ? tape.span_s_ / static_cast<double>(rows - 1) : 1.0 / 30.0;
  tape.loop_length_s_ = tape.span_s_ + mean_dt_s;
  return tape;
}

std::optional<PlayPublication> PlayTape::publication(std::uint64_t k, double rate_hz,
                                                     bool loop) const {
  PlayPublication p;
  if (rate_hz > 0.0) {
    p.t_rel_s = static_cast<double>(k) / rate_hz;
    if (!loop && p.t_rel_s > span_s_ + 1e-9) {
      return std::nullopt;
    }
    p.loop = static_cast<std::uint64_t>(p.t_rel_s / loop_length_s_);
    p.t_local_s = p.t_rel_s - static_cast<double>(p.loop) * loop_length_s_;
    return p;
  }
  const std::size_t rows = rec_.sampleCount();
  p.loop = k / rows;
  if (!loop && p.loop > 0) {
    return std::nullopt;
  }
  p.t_local_s = rec_.t_s[k % rows] - t_first_;
  p.t_rel_s = static_cast<double>(p.loop) * loop_length_s_ + p.t_local_s;
  return p;
}

void PlayTape::positionsAt(double t_local_s, const ColumnPlan& plan,
                           const std::vector<double>& held_rad, double* position_rad) const {
  const std::vector<double>& t_s = rec_.t_s;
  const std::size_t rows = rec_.sampleCount();
  const double t = t_first_ + std::clamp(t_local_s, 0.0, span_s_);
  const auto it = std::upper_bound(t_s.begin(), t_s.end(), t);
  const std::size_t hi =
      std::min<std::size_t>(static_cast<std::size_t>(it - t_s.begin()), rows - 1);
  const std::size_t lo = hi == 0 ? 0 : hi - 1;
  const double dt = t_s[hi] - t_s[lo];
  const double a = dt > 0.0 ? std::clamp((t - t_s[lo]) / dt, 0.0, 1.0) : 0.0;
  for (std::size_t j = 0; j < plan.source.size(); ++j) {
    const int c = plan.source[j];
    position_rad[j] = c < 0 ? held_rad[j]
                            : (1.0 - a) * q_rad_(static_cast<Eigen::Index>(lo), c) +
                                  a * q_rad_(static_cast<Eigen::Index>(hi), c);
  }
}

}  // namespace skillsynth::cli
