#include "skillsynth/host/grid_resampler.hpp"

namespace skillsynth::host {

void GridResampler::add(double t_s, const std::vector<double>& values) {
  if (have_last_ && !(t_s > last_t_)) {
    return;
  }
  if (rate_hz_ <= 0.0) {
    t_out_.push_back(t_s);
    rows_.push_back(values);
  } else {
    // Grid times from the sample count, never accumulated: t_k = k / R.
    for (;;) {
      const double t_k = static_cast<double>(next_k_) / rate_hz_;
      if (t_k > t_s + 1e-12) {
        break;
      }
      if (!have_last_ || t_k >= t_s - 1e-12) {
        rows_.push_back(values);
      } else if (between_ == Between::kHold) {
        rows_.push_back(last_);
      } else {
        const double w = (t_k - last_t_) / (t_s - last_t_);
        std::vector<double> row(values.size());
        for (std::size_t j = 0; j < values.size(); ++j) {
          row[j] = (1.0 - w) * last_[j] + w * values[j];
        }
        rows_.push_back(std::move(row));
      }
      t_out_.push_back(t_k);
      ++next_k_;
    }
  }
  have_last_ = true;
  last_t_ = t_s;
  last_ = values;
}

}  // namespace skillsynth::host
