#pragma once
// Reading what a spawned process wrote to its log (logPath(name) in the
// fixtures): the whole text, and the JSON report the CLI prints last with
// --json.

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace skillsynth::test {

/// The whole file ("" when it does not exist).
inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The last line of `path` that is a JSON object (discarded when it does not
/// parse; null when there is none).
inline nlohmann::json lastJson(const std::string& path) {
  std::istringstream in(slurp(path));
  std::string line;
  nlohmann::json j;
  while (std::getline(in, line)) {
    if (!line.empty() && line.front() == '{') {
      j = nlohmann::json::parse(line, nullptr, false);
    }
  }
  return j;
}

}  // namespace skillsynth::test
