// `skillsynth command enable|disable|hold|estop|reset`: sends an operator
// command and waits for the controller to acknowledge it in its status.

#include <chrono>
#include <cstdint>
#include <iostream>
#include <memory>
#include <string>

#include "command_registry.hpp"
#include "skillsynth/host/dds/controller_client.hpp"
#include "skillsynth/host/dds/status_text.hpp"

namespace skillsynth::cli {
namespace {

struct CommandOptions {
  std::string kind;
  std::uint32_t domain = 0;
  std::string robot;
  double timeout_s = 5.0;
  bool json = false;
};

int runCommand(const CommandOptions& o) {
  const auto kind = host::dds::commandKindFromName(o.kind);
  if (!kind) {
    std::cerr << "skillsynth command: unknown command '" << o.kind
              << "' (enable, disable, hold, estop, reset)\n";
    return kExitBadInput;
  }
  const host::dds::Domain domain(o.domain);
  const auto timeout = std::chrono::milliseconds(static_cast<std::int64_t>(o.timeout_s * 1000.0));
  const host::dds::CommandResult r = host::dds::sendCommand(domain, o.robot, *kind, timeout);
  nlohmann::json j{{"command", o.kind},
                   {"sequence", r.sequence},
                   {"delivered", r.delivered},
                   {"acknowledged", r.acknowledged}};
  if (r.status) {
    j["status"] = host::dds::statusToJson(*r.status);
  }
  if (o.json) {
    std::cout << j.dump() << "\n";
  }
  if (!r.delivered) {
    std::cerr << "skillsynth command: no controller on domain " << o.domain << " within "
              << o.timeout_s << " s\n";
    return kExitFailed;
  }
  if (!r.acknowledged) {
    std::cerr << "skillsynth command: " << o.kind << " not acknowledged within " << o.timeout_s
              << " s\n";
    return kExitFailed;
  }
  if (!o.json) {
    std::cerr << "skillsynth command: " << o.kind << " acknowledged by "
              << host::dds::robotIdOf(r.status->robot_id) << ", state "
              << host::dds::statusToJson(*r.status)["state"].get<std::string>() << "\n";
  }
  return kExitOk;
}

const CommandRegistration kRegistration{
    "command", "send enable|disable|hold|estop|reset and wait for the acknowledgement",
    [](CLI::App& sub) {
      auto o = std::make_shared<CommandOptions>();
      sub.add_option("kind", o->kind, "enable, disable, hold, estop or reset")
          ->required()
          ->check(CLI::IsMember({"enable", "disable", "hold", "estop", "reset"}));
      sub.add_option("--domain", o->domain, "DDS domain id")->capture_default_str();
      sub.add_option("--robot", o->robot, "robot id (default: any controller)");
      sub.add_option("--timeout", o->timeout_s, "seconds to wait for the acknowledgement")
          ->capture_default_str()
          ->check(CLI::PositiveNumber);
      sub.add_flag("--json", o->json, "print one JSON object on stdout");
      return [o] { return runCommand(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
