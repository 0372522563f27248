#pragma once
// `skillsynth learn`'s options (learn_command.cpp registers them) and the
// reading of the two comma lists among them, --robots and --free.

#include <string>
#include <vector>

namespace skillsynth::cli {

struct LearnCliOptions {
  std::string dir;
  std::string robots = "ur5,ur10,iiwa7";
  std::string config_dir = "config";
  std::string output;
  int max_segments = 0;
  unsigned seed = 1;
  std::string free = "offset";
  bool plot = false;
  bool json = false;
};

/// The embodiment map's parameters CMA-ES may move (--free).
struct FreeMapParameters {
  bool offset = false;
  bool rotation = false;
  bool scale = false;
};

/// The items of a comma-separated list; empty items ("a,,b", a trailing comma) are dropped.
[[nodiscard]] std::vector<std::string> splitCommas(const std::string& text);

/// --free's value, e.g. "offset,scale". Throws host::InputError naming the
/// first item that is not offset, rotation or scale.
[[nodiscard]] FreeMapParameters parseFreeMapParameters(const std::string& text);

}  // namespace skillsynth::cli
