#pragma once
// `skillsynth swap-bench`'s options (swap_bench_command.cpp registers them)
// and what they ask of the bench: the conditions to prepare the tape in, the
// suite to play each in and the soft start, settled before any run so a bad
// option is refused before minutes of simulation.

#include <optional>
#include <string>
#include <vector>

#include "skillsynth/host/physics/ball_placement.hpp"
#include "skillsynth/host/physics/bench_run.hpp"
#include "skillsynth/host/physics/playback_lead_in.hpp"
#include "skillsynth/host/physics/swap_suite.hpp"
#include "skillsynth/host/recording.hpp"
#include "skillsynth/host/traj/prepare_recording.hpp"

namespace skillsynth::cli {

struct SwapBenchOptions {
  std::string tape;
  std::string robot = "config/gifu_hand.yaml";
  double speedup = 0.0;  // 0: the whole study (or --improved's)
  bool improved = false;
  bool ablate_kicks = false;
  /// prepare's kick threshold for every smoothed condition; the study's
  /// 4.5 deg by default. A tape whose kicks are smaller (a searched one) needs
  /// a lower one, or prepare finds no kick to keep or to take out.
  double kick_threshold_deg = 4.5;
  /// prepare's smoothing and loop blend for every condition (the study's
  /// defaults when absent): a tape swap-improve prepared with other ones
  /// plays here as it did there (its swap-improve comment gives them).
  std::optional<double> sigma2_s2;
  std::optional<double> kernels_per_s;
  std::optional<double> loop_blend_s;
  double seconds = 60.0;
  int suite = 14;
  /// swap-improve's held-out suite (variant 1) instead of the training one,
  /// so its judgement's runs can be read one by one.
  bool held_out = false;
  bool nominal = false;
  int seeds = 5;
  int first_seed = 1;
  std::vector<double> alphas{1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0};
  std::vector<std::string> only;  // perturbations of the suite to run; empty: all
  std::string trace;
  std::string plot;
  double timestep_s = 0.0;  // 0: the description's
  std::string start_protocol = host::physics::toString(host::physics::RunOptions{}.start);
  /// The playback's soft start for every run (playback_lead_in.hpp); absent:
  /// --improved's tape line's, else none.
  std::optional<double> lead_in_s;
  std::optional<double> lead_in_from;
  bool json = false;
};

struct SwapBenchPlan {
  std::vector<host::physics::TapeCondition> conditions;
  std::vector<host::physics::Perturbation> suite;
  /// The tape's swap-improve preparation under --improved.
  std::optional<host::traj::PrepareOptions> improved;
  host::physics::PlaybackLeadIn lead_in;
  int seeds = 1;  ///< per perturbation; --nominal has one
};

/// The plan for TAPE (read from o.tape, its name in messages). Throws
/// host::InputError when --improved finds no swap-improve line, and
/// std::invalid_argument naming the option for a bad lead-in, --ablate-kicks
/// without a speed-up, or --only with --nominal or an unknown name.
[[nodiscard]] SwapBenchPlan planSwapBench(const SwapBenchOptions& o, const host::Recording& tape);

}  // namespace skillsynth::cli
