#pragma once
// `skillsynth swap-bench`'s report: the JSON object --json prints (the
// options it ran with, each condition's score and runs, the totals), the
// --trace CSV and the --plot sweep's points, built from the bench's results
// so the figures a study quotes can be checked without running the bench.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "skillsynth/host/physics/ball_placement.hpp"
#include "skillsynth/host/physics/bench_run.hpp"
#include "skillsynth/host/physics/swap_plot.hpp"
#include "skillsynth/host/physics/swap_suite.hpp"
#include "skillsynth/host/recording.hpp"
#include "skillsynth/host/traj/prepare_recording.hpp"
#include "swap_bench_plan.hpp"

namespace skillsynth::cli {

/// The report's head: what the runs were asked (tape, seconds, seeds, suite,
/// the first condition's preparation, start protocol, lead-in).
[[nodiscard]] nlohmann::json benchHeadJson(const SwapBenchOptions& o, const SwapBenchPlan& plan,
                                           host::physics::StartProtocol start);

/// One condition's score, its runs one by one with their streaks and windows
/// (the study's target B: swaps in a 60 s window) over SECONDS a run.
[[nodiscard]] nlohmann::json conditionJson(const host::physics::ConditionScore& c,
                                           double tape_period_s, double seconds);

/// The kicks prepare found in TAPE (their joints named from its columns).
[[nodiscard]] nlohmann::json kicksFoundJson(const std::vector<host::traj::PlacedKick>& kicks,
                                            const host::Recording& tape);

/// The conditions' sums, the report's tail.
struct BenchTotals {
  int swaps = 0;
  int drops = 0;
  double simulated_s = 0.0;
  double wall_s = 0.0;
  double cpu_s = 0.0;

  void add(const host::physics::ConditionScore& c);
  /// swaps, drops, simulated/wall/CPU seconds and the real-time factors.
  void writeTo(nlohmann::json& out) const;
};

/// The first run's ball centres, t >= 0, as t,a_x,a_y,a_z,b_x,b_y,b_z in m.
[[nodiscard]] std::string traceCsv(const std::vector<host::physics::BallSample>& trace);

/// The speed-up sweep's points among the reported conditions (CONDITIONS as
/// conditionJson wrote them), by alpha: speedup_A at A, smooth_kicks at 1
/// unless ALPHAS has its own 1; no "_no_kicks" ablation.
[[nodiscard]] std::vector<host::physics::SpeedupPoint> speedupPoints(
    const nlohmann::json& conditions, const std::vector<double>& alphas);

}  // namespace skillsynth::cli
