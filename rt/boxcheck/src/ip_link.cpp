#include "skillsynth/rt/boxcheck/ip_link.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <nlohmann/json.hpp>
#include <vector>

extern char** environ;

namespace skillsynth::rt::boxcheck {

IpLinkRun runIpLink(const std::string& iface) {
  IpLinkRun run;
  int fds[2];
  if (::pipe(fds) != 0) {
    run.error = std::string("pipe: ") + std::strerror(errno);
    return run;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  std::vector<std::string> args{"ip", "-details", "-json", "link", "show", "dev", iface};
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (std::string& a : args) {
    argv.push_back(a.data());
  }
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, "ip", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  if (rc != 0) {
    ::close(fds[0]);
    run.error = std::string("cannot run ip (iproute2): ") + std::strerror(rc);
    return run;
  }
  char buf[4096];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) {
        continue;
      }
      break;
    }
    run.output.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  run.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!run.ok) {
    run.error = "ip link show dev " + iface + " failed (no such interface?)";
  }
  return run;
}

std::optional<CanLinkDetails> parseIpLinkJson(std::string_view json, std::string& error) {
  const nlohmann::json doc = nlohmann::json::parse(json, nullptr, false);
  if (doc.is_discarded() || !doc.is_array() || doc.empty() || !doc[0].is_object()) {
    error = "ip -details -json link show: not a JSON array of links";
    return std::nullopt;
  }
  CanLinkDetails details;
  const nlohmann::json& link = doc[0];
  if (!link.contains("linkinfo")) {
    details.kind = link.value("link_type", std::string());
    return details;
  }
  const nlohmann::json& info = link["linkinfo"];
  details.kind = info.value("info_kind", std::string());
  if (!info.contains("info_data") || !info["info_data"].is_object()) {
    return details;
  }
  const nlohmann::json& data = info["info_data"];
  details.state = data.value("state", std::string());
  if (data.contains("bittiming") && data["bittiming"].contains("bitrate")) {
    details.bitrate_bit_s = data["bittiming"]["bitrate"].get<double>();
  }
  if (data.contains("data_bittiming") && data["data_bittiming"].contains("bitrate")) {
    details.data_bitrate_bit_s = data["data_bittiming"]["bitrate"].get<double>();
  }
  return details;
}

}  // namespace skillsynth::rt::boxcheck
