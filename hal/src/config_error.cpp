#include "skillsynth/hal/config_error.hpp"

#include <utility>

namespace skillsynth::hal {
namespace {

std::string formatMessage(const std::string& file, int line, const std::string& field,
                          const std::string& problem) {
  std::string msg = file;
  if (line > 0) {
    msg += ':' + std::to_string(line);
  }
  msg += ": ";
  if (!field.empty()) {
    msg += field + ": ";
  }
  return msg + problem;
}

}  // namespace

ConfigError::ConfigError(std::string file, int line, std::string field, std::string problem)
    : std::runtime_error(formatMessage(file, line, field, problem)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

}  // namespace skillsynth::hal
