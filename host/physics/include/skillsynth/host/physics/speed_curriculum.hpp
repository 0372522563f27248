#pragma once
// swap-improve's speed curriculum: the tape cannot be sped up in one step
// (swap_fast.csv drops above alpha 2.5: 19/70 runs clean at 3, 9/70 at 4), so
// the search trains one speed-up after the other, each stage starting from
// the last kept stage's best validated point, and keeps a stage only when its
// validation is clean enough. Pure logic, no bench: the caller runs the
// stages. Non-RT host code.

#include <optional>
#include <vector>

namespace skillsynth::host::physics {

/// One stage's outcome, as its search validated it.
struct CurriculumStage {
  double alpha = 1.0;  ///< the stage's speed-up (the search's floor)
  /// The speed-up of the stage's best point (the search may go above the
  /// floor); a kept stage's retries and next stages start above it.
  double reached_alpha = 0.0;
  int clean_runs = 0;  ///< of the best validated point
  int runs = 0;
  double swaps_per_minute = 0.0;
  bool kept = false;
};

/// Which speed-up to train next.
///
/// The planned speed-ups are tried in increasing order, each above the last
/// kept one (the larger of its floor and the speed-up it reached). A stage is kept when it has
/// `required_clean` clean runs or more. A stage that is not kept is retried at the geometric
/// midpoint between the last kept speed-up and its own, at most `retries` times in a row; the next
/// failure, or a midpoint less than kMinStepRatio above the kept speed-up,
/// ends the curriculum. After a kept retry the failed planned speed-up is
/// tried again from the better start.
class SpeedCurriculum {
 public:
  /// Smallest speed-up ratio between a kept stage and the next one.
  static constexpr double kMinStepRatio = 1.04;

  /// Throws std::invalid_argument for start_alpha <= 0, required_clean < 0
  /// or retries < 0. Planned speed-ups not above start_alpha are skipped.
  SpeedCurriculum(double start_alpha, std::vector<double> planned, int required_clean, int retries);

  /// The speed-up of the next stage; empty when the curriculum is over.
  [[nodiscard]] std::optional<double> next() const;
  /// Records the stage next() named (its alpha is taken from next(), not
  /// `stage`); sets and returns whether it was kept. Throws std::logic_error
  /// when the curriculum is over.
  bool report(CurriculumStage stage);

  [[nodiscard]] double keptAlpha() const { return kept_alpha_; }
  [[nodiscard]] int requiredClean() const { return required_clean_; }
  [[nodiscard]] const std::vector<CurriculumStage>& stages() const { return stages_; }

 private:
  double kept_alpha_;
  std::vector<double> planned_;  ///< sorted, increasing
  int required_clean_;
  int retries_;
  int failures_in_row_ = 0;
  std::optional<double> retry_;
  bool over_ = false;
  std::vector<CurriculumStage> stages_;
};

}  // namespace skillsynth::host::physics
