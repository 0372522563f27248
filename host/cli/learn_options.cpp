#include "learn_options.hpp"

#include <sstream>

#include "skillsynth/host/input_error.hpp"

namespace skillsynth::cli {

std::vector<std::string> splitCommas(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) {
      out.push_back(item);
    }
  }
  return out;
}

FreeMapParameters parseFreeMapParameters(const std::string& text) {
  FreeMapParameters free;
  for (const auto& f : splitCommas(text)) {
    if (f == "offset") {
      free.offset = true;
    } else if (f == "rotation") {
      free.rotation = true;
    } else if (f == "scale") {
      free.scale = true;
    } else {
      throw host::InputError("--free: unknown parameter '" + f + "' (offset, rotation, scale)");
    }
  }
  return free;
}

}  // namespace skillsynth::cli
