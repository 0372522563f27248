#pragma once
// `skillsynth embody`'s options (embody_command.cpp registers them) and what
// the embodiment mapping is asked from them: the free parameters and CMA-ES
// settings, and the tool orientation a fixed-orientation mapping keeps.

#include <Eigen/Core>
#include <string>

#include "skillsynth/host/learn/embodiment.hpp"
#include "skillsynth/host/learn/embodiment_target.hpp"

namespace skillsynth::cli {

struct EmbodyCliOptions {
  std::string segment;
  std::string robot;
  std::string output;
  std::string frames;
  std::string orientation = "fixed";
  std::string tool_rotvec;  ///< empty: the description's, else pointing down (pi, 0, 0)
  std::string free = "offset";
  std::string plot;
  int window = 5;
  int max_evaluations = 0;
  unsigned seed = 1;
  bool write_failed = false;
  bool json = false;
};

/// --free (each parameter named anywhere in it is free), --window, --seed
/// and --max-evaluations.
[[nodiscard]] host::learn::EmbodimentOptions embodimentOptions(const EmbodyCliOptions& o);

/// The orientation the tool keeps: --tool-rotvec's, else the description's
/// (default pointing down, rotation vector (pi, 0, 0)). Throws
/// host::InputError naming --tool-rotvec when it is not three numbers.
[[nodiscard]] Eigen::Matrix3d fixedToolRotation(const EmbodyCliOptions& o,
                                                const host::learn::EmbodimentTarget& target);

}  // namespace skillsynth::cli
