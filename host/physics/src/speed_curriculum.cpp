#include "skillsynth/host/physics/speed_curriculum.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace skillsynth::host::physics {

SpeedCurriculum::SpeedCurriculum(double start_alpha, std::vector<double> planned,
                                 int required_clean, int retries)
    : kept_alpha_(start_alpha),
      planned_(std::move(planned)),
      required_clean_(required_clean),
      retries_(retries) {
  if (!(start_alpha > 0.0) || required_clean < 0 || retries < 0) {
    throw std::invalid_argument("speed curriculum: start alpha " + std::to_string(start_alpha) +
                                ", required clean runs " + std::to_string(required_clean) +
                                ", retries " + std::to_string(retries) +
                                ": need alpha > 0 and the others >= 0");
  }
  std::sort(planned_.begin(), planned_.end());
}

std::optional<double> SpeedCurriculum::next() const {
  if (over_) {
    return std::nullopt;
  }
  if (retry_) {
    return retry_;
  }
  const auto it = std::upper_bound(planned_.begin(), planned_.end(), kept_alpha_);
  if (it == planned_.end()) {
    return std::nullopt;
  }
  return *it;
}

bool SpeedCurriculum::report(CurriculumStage stage) {
  const std::optional<double> alpha = next();
  if (!alpha) {
    throw std::logic_error("speed curriculum: a stage reported after the curriculum ended");
  }
  stage.alpha = *alpha;
  stage.kept = stage.clean_runs >= required_clean_;
  stages_.push_back(stage);
  retry_.reset();
  if (stage.kept) {
    kept_alpha_ = std::max(stage.alpha, stage.reached_alpha);
    failures_in_row_ = 0;
    return true;
  }
  ++failures_in_row_;
  // Half the step, in log alpha: the speed-up that failed may be one step too far.
  const double midpoint = std::sqrt(kept_alpha_ * stage.alpha);
  if (failures_in_row_ > retries_ || midpoint < kept_alpha_ * kMinStepRatio) {
    over_ = true;
  } else {
    retry_ = midpoint;
  }
  return false;
}

}  // namespace skillsynth::host::physics
