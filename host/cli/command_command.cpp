// `skillsynth command enable|disable|hold|estop|reset`: sends an operator
// command and waits for the controller to report its result in its status:
// exit 0 accepted, 1 refused (the reason printed) or never acknowledged.

#include <chrono>
#include <cstdint>
#include <iostream>
#include <memory>
#include <string>

#include "command_registry.hpp"
#include "domain_options.hpp"
#include "skillsynth/host/dds/controller_client.hpp"
#include "skillsynth/host/dds/status_text.hpp"

namespace skillsynth::cli {
namespace {

struct CommandOptions {
  std::string kind;
  std::uint32_t domain = 0;
  std::string security;
  std::string robot;
  double timeout_s = 5.0;
  double lifespan_s = 1.0;
  bool json = false;
};

/// The controller's reason, for people.
std::string explain(const CommandOptions& o, const host::dds::CommandResult& r) {
  std::string why = r.reason;
  if (r.reason == "not_allowed_in_state") {
    const char* state = host::dds::stateName(r.judged_in_state);
    why += std::string(" (the controller was ") + state;
    if (r.status && r.status->fault_code != 0) {
      why += ", fault " + host::dds::statusToJson(*r.status)["fault"].get<std::string>();
    }
    if (o.kind == "enable" && r.judged_in_state == skillsynth_proto_SAFETY_STATE_ENABLED) {
      why += "; disable first to hand the stream to a new owner";
    } else if (r.judged_in_state == skillsynth_proto_SAFETY_STATE_FAULT ||
               r.judged_in_state == skillsynth_proto_SAFETY_STATE_ESTOP) {
      why += "; reset first";
    }
    why += ")";
  } else if (r.reason == "robot_id_required") {
    why += " (enable, reset and home must name the robot: --robot ID)";
  } else if (r.reason == "not_referenced") {
    why += " (a joint is not homed yet: `skillsynth home --robot ID` first)";
  } else if (r.reason == "position_unknown") {
    why += " (a joint lost its position in an outage: home it again)";
  } else if (r.reason == "expired") {
    why += " (it arrived after its lifespan: a slow network, or raise --lifespan)";
  }
  return why;
}

int runCommand(const CommandOptions& o) {
  const auto kind = host::dds::commandKindFromName(o.kind);
  if (!kind) {
    std::cerr << "skillsynth command: unknown command '" << o.kind
              << "' (enable, disable, hold, estop, reset)\n";
    return kExitBadInput;
  }
  if (o.robot.empty() && (o.kind == "enable" || o.kind == "reset")) {
    std::cerr << "skillsynth command: " << o.kind
              << " must name the robot: --robot ID (its robot id, see `skillsynth status`)\n";
    return kExitBadInput;
  }
  const host::dds::Domain domain(o.domain, o.security);
  const auto timeout = std::chrono::milliseconds(static_cast<std::int64_t>(o.timeout_s * 1000.0));
  const auto lifespan = std::chrono::milliseconds(static_cast<std::int64_t>(o.lifespan_s * 1000.0));
  const host::dds::CommandResult r =
      host::dds::sendCommand(domain, o.robot, *kind, timeout, lifespan);
  nlohmann::json j{{"command", o.kind},
                   {"sequence", r.sequence},
                   {"delivered", r.delivered},
                   {"acknowledged", r.acknowledged},
                   {"result", !r.acknowledged ? "unknown"
                              : r.accepted    ? "accepted"
                                              : "refused"},
                   {"reason", r.reason},
                   {"valid_until_ns", r.valid_until_ns}};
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
  if (!r.accepted) {
    std::cerr << "skillsynth command: " << o.kind << " refused by "
              << host::dds::robotIdOf(r.status->robot_id) << ": " << explain(o, r) << "\n";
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
    "command", "send enable|disable|hold|estop|reset and wait for its result (exit 1 refused)",
    [](CLI::App& sub) {
      auto o = std::make_shared<CommandOptions>();
      sub.add_option("kind", o->kind, "enable, disable, hold, estop or reset")
          ->required()
          ->check(CLI::IsMember({"enable", "disable", "hold", "estop", "reset"}));
      addDomainOptions(sub, o->domain, o->security);
      addRobotOption(sub, o->robot,
                     "robot id; required for enable and reset (default: any controller)");
      sub.add_option("--timeout", o->timeout_s, "seconds to wait for the acknowledgement")
          ->capture_default_str()
          ->check(CLI::PositiveNumber);
      sub.add_option("--lifespan", o->lifespan_s,
                     "seconds after which the controller must not act on the command")
          ->capture_default_str()
          ->check(CLI::Range(0.001, 10.0));
      sub.add_flag("--json", o->json, "print one JSON object on stdout");
      return [o] { return runCommand(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
