// `skillsynth status`: the controller's current status, once. The status topic
// is transient-local, so a fresh reader gets the last status at once.

#include <chrono>
#include <cstdint>
#include <iostream>
#include <string>

#include "command_registry.hpp"
#include "domain_options.hpp"
#include "skillsynth/host/dds/controller_client.hpp"
#include "skillsynth/host/dds/status_text.hpp"

namespace skillsynth::cli {
namespace {

struct StatusOptions {
  std::uint32_t domain = 0;
  std::string security;
  std::string robot;
  double timeout_s = 3.0;
  bool json = false;
};

int runStatus(const StatusOptions& o) {
  const host::dds::Domain domain(o.domain, o.security);
  host::dds::Reader<host::dds::Status> reader(domain);
  const auto status = host::dds::waitForStatus(reader, o.robot,
                                               std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                   std::chrono::duration<double>(o.timeout_s)));
  if (!status) {
    std::cerr << "skillsynth status: no controller" << (o.robot.empty() ? "" : " '" + o.robot + "'")
              << " answered on domain " << o.domain << " within " << o.timeout_s << " s\n";
    if (o.json) {
      std::cout << nlohmann::json{{"ok", false}, {"error", "no controller answered"}}.dump()
                << "\n";
    }
    return kExitFailed;
  }
  if (o.json) {
    std::cout << host::dds::statusToJson(*status).dump() << "\n";
  } else {
    std::cout << host::dds::statusToText(*status);
  }
  return kExitOk;
}

const CommandRegistration kRegistration{
    "status", "print the controller's current status once (exit 1 when none answers)",
    [](CLI::App& sub) {
      auto o = std::make_shared<StatusOptions>();
      addDomainOptions(sub, o->domain, o->security);
      addRobotOption(sub, o->robot);
      sub.add_option("--timeout", o->timeout_s, "seconds to wait for a controller")
          ->capture_default_str()
          ->check(CLI::PositiveNumber);
      sub.add_flag("--json", o->json, "print one JSON object on stdout");
      return [o] { return runStatus(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
