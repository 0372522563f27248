#pragma once
// The one exception type of configuration loading: bad input in a robot
// description (or any other YAML/CSV file a tool reads at start-up).

#include <stdexcept>
#include <string>

namespace skillsynth::hal {

/// A configuration file is invalid. what() reads `file:line: field: problem`,
/// e.g. `config/gifu_hand.yaml:57: actuators[3].encoder.counter_bits: must be
/// 16, 24 or 32, got 12`. Thrown only at start-up (non-RT).
class ConfigError : public std::runtime_error {
 public:
  /// @param file   the file (or the name given for a string) the problem is in
  /// @param line   1-based line, or 0 when no line applies (file not readable)
  /// @param field  dotted path of the offending field, may be empty
  /// @param problem what is wrong, in words
  ConfigError(std::string file, int line, std::string field, std::string problem);

  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  /// 1-based line of the offending value, 0 when unknown.
  [[nodiscard]] int line() const noexcept { return line_; }
  [[nodiscard]] const std::string& field() const noexcept { return field_; }
  [[nodiscard]] const std::string& problem() const noexcept { return problem_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
  std::string problem_;
};

}  // namespace skillsynth::hal
