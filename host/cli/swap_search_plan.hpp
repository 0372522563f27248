#pragma once
// `skillsynth swap-search`'s options (swap_search_command.cpp registers them)
// and the search they ask of host/physics/swap_search: the family, its start,
// the suite and the weights, settled and refused before the first candidate.

#include <cstdint>
#include <string>
#include <vector>

#include "skillsynth/host/physics/swap_search.hpp"

namespace skillsynth::cli {

struct SwapSearchCliOptions {
  std::string output;
  std::string robot = "config/gifu_hand.yaml";
  std::uint64_t seed = 1;
  long budget = 600;
  double period_s = 7.5;
  double periods = 2.0;
  int suite = 14;  // the pool of perturbations; 0: nominal only
  int per_eval = 4;
  int validate_every = 4;
  double validate_periods = 4.0;
  int validate_seeds = 1;
  int population = 0;
  std::string from;
  std::string family = "keyframes";
  std::string start = "tray";
  double sigma0 = 0.15;
  double speedup = 0.0;
  std::vector<std::string> weights;  // NAME=W
  bool checkpoint = false;
  bool validate_best_draw = false;
  bool json = false;
};

/// What searchSwapTape is asked, all but the checkpoint (a file the command
/// writes). Reads --from's tape; throws host::InputError for it or a bad
/// --weight, std::invalid_argument for --from with --family wave.
[[nodiscard]] host::physics::SwapSearchOptions planSwapSearch(const SwapSearchCliOptions& o);

/// The tape period the runs play: --period, sped up by --speedup when given.
[[nodiscard]] double playedPeriodS(const SwapSearchCliOptions& o);

}  // namespace skillsynth::cli
