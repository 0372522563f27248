#pragma once
// Bad input from a file or the command line: the message names the file and
// line (or the field). The CLI maps it to exit status 2.

#include <stdexcept>
#include <string>

namespace skillsynth::host {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "file:line: what" (line 0: "file: what").
[[nodiscard]] inline std::string locate(const std::string& file, std::size_t line,
                                        const std::string& what) {
  return line == 0 ? file + ": " + what : file + ":" + std::to_string(line) + ": " + what;
}

}  // namespace skillsynth::host
