#pragma once
// Reading what a spawned process wrote to its log (logPath(name) in the
// fixtures): the whole text, and the JSON report the CLI prints last with
// --json, and the address a listener reports it bound.

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <string_view>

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

/// The ADDR:PORT after the first "listening on " in `path` ("" when there is
/// none yet). Listeners started on port 0 bind a free port and say which:
/// tests that run at once (worktrees, sanitizer builds) never share one.
inline std::string listenedEndpoint(const std::string& path) {
  static constexpr std::string_view kTag = "listening on ";
  const std::string text = slurp(path);
  const std::size_t at = text.find(kTag);
  if (at == std::string::npos) {
    return {};
  }
  const std::size_t from = at + kTag.size();
  const std::size_t end = text.find_first_of(", \n", from);
  return text.substr(from, end == std::string::npos ? std::string::npos : end - from);
}

}  // namespace skillsynth::test
