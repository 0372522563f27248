#pragma once
// The progress bar of long host commands, on standard error:
// `  [#####     ] 12/40`, redrawn in place, a newline when done.

#include <cstdio>
#include <string>

namespace skillsynth::cli {

inline void progressBar(std::size_t done, std::size_t total) {
  const int width = 40;
  const auto filled = static_cast<int>(total > 0 ? width * done / total : width);
  std::fprintf(stderr, "\r  [%s%s] %zu/%zu",
               std::string(static_cast<std::size_t>(filled), '#').c_str(),
               std::string(static_cast<std::size_t>(width - filled), ' ').c_str(), done, total);
  if (done == total) {
    std::fprintf(stderr, "\n");
  }
}

}  // namespace skillsynth::cli
