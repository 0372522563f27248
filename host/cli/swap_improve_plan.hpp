#pragma once
// `skillsynth swap-improve`'s options (swap_improve_command.cpp registers
// them) and the search and judgement they ask of host/physics/swap_improve:
// the start point, its box, the training and held-out suites, the curriculum,
// settled and refused before any candidate is played.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "skillsynth/hal/robot_config.hpp"
#include "skillsynth/host/physics/ball_placement.hpp"
#include "skillsynth/host/physics/bench_run.hpp"
#include "skillsynth/host/physics/playback_lead_in.hpp"
#include "skillsynth/host/physics/swap_improve.hpp"

namespace skillsynth::cli {

struct SwapImproveCliOptions {
  std::string tape;
  std::string output;
  std::string robot = "config/gifu_hand.yaml";
  std::uint64_t seed = 1;
  long budget = 160;
  double start_alpha = 1.0;
  double max_alpha = 12.0;
  double period_s = 7.5;
  int suite = 14;
  int per_eval = 3;
  int validate_every = 3;
  double seconds = 15.0;
  double validate_seconds = 30.0;
  int validate_seeds = 1;
  int holdout_seeds = 2;
  double holdout_seconds = 60.0;
  double sigma0 = 0.15;
  int population = 0;
  std::string start_protocol = host::physics::toString(host::physics::RunOptions{}.start);
  double loop_blend_s = 0.3;
  double sigma2_s2 = 0.1;
  double kernels_per_s = 8.0;
  bool free_keyframes = false;
  std::vector<double> stages;
  long stage_budget = 0;
  int stage_slack = 1;
  int stage_retries = 1;
  std::string keyframes_out;
  bool validate_best_draw = false;
  bool no_kicks = false;
  std::vector<std::string> weights;  // NAME=W
  host::physics::PlaybackLeadIn lead_in;
  bool json = false;
};

/// What improveSkill is asked for the swap-search tape whose keyframe
/// parameters are KEYFRAMES, on ROBOT (the box of --free-keyframes). Throws
/// host::InputError for a bad --weight, std::invalid_argument for a bad
/// --start-protocol or lead-in, a
/// --alpha above --max-alpha, or a --stages speed-up outside (--alpha,
/// --max-alpha].
[[nodiscard]] host::physics::SwapImproveOptions planSwapImprove(const SwapImproveCliOptions& o,
                                                                const Eigen::VectorXd& keyframes,
                                                                const hal::RobotConfig& robot);

}  // namespace skillsynth::cli
