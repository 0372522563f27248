#include "skillsynth/host/learn/demonstration.hpp"

#include "skillsynth/host/input_error.hpp"

namespace skillsynth::host::learn {

double Demonstration::periodS() const {
  return t_s.size() < 2 ? 0.0 : t_s[1] - t_s[0];
}

Eigen::MatrixXd downsample(const Eigen::MatrixXd& samples, int step) {
  const Eigen::Index kept = (samples.rows() + step - 1) / step;
  Eigen::MatrixXd out(kept, samples.cols());
  for (Eigen::Index i = 0; i < kept; ++i) {
    out.row(i) = samples.row(i * step);
  }
  return out;
}

Eigen::VectorXd trackSpeed(const Eigen::MatrixXd& positions, double period_s) {
  Eigen::VectorXd speed = Eigen::VectorXd::Zero(positions.rows());
  for (Eigen::Index i = 1; i < positions.rows(); ++i) {
    speed(i) = (positions.row(i) - positions.row(i - 1)).norm() / period_s;
  }
  return speed;
}

Demonstration makeDemonstration(const MocapRecording& rec, const DemonstrationOptions& o) {
  if (o.step < 1) {
    throw InputError("down-sampling step must be at least 1, got " + std::to_string(o.step));
  }
  Demonstration d;
  d.source = rec.source;
  d.marker = o.marker;
  d.position_m = downsample(markerTrack(rec, o.marker, o.max_gap_samples), o.step);
  for (Eigen::Index i = 0; i < d.position_m.rows(); ++i) {
    const auto k = static_cast<std::size_t>(i * o.step);
    d.frames.push_back(rec.frames[k]);
    d.t_s.push_back(rec.t_s[k]);
    if (i > 0 && d.t_s.back() <= d.t_s[d.t_s.size() - 2]) {
      throw InputError(locate(rec.source, rec.lines[k], "Time does not increase"));
    }
  }
  if (d.size() < 3) {
    throw InputError(locate(rec.source, 0,
                            "only " + std::to_string(d.size()) +
                                " samples after down-sampling, at least 3 are needed"));
  }
  d.speed_m_s = trackSpeed(d.position_m, d.periodS());
  return d;
}

}  // namespace skillsynth::host::learn
