// `skillsynth home --robot ID [--joints a,b,...] [--save FILE]`: references the controller's
// joints (docs/safety.md, Homing). Sends `home` (the controller must be
// DISABLED), follows the homing in the controller's status with a line per
// joint as its phase changes, and ends when the controller leaves HOMING:
// exit 0 when every joint asked for is referenced, 1 on a refusal, a FAULT
// (the joint and the reason printed) or a timeout, 2 on bad usage (an
// unknown joint name). --save writes the offsets of every referenced joint
// afterwards (hal/stored_offsets.hpp), atomically, for the joints whose
// absolute encoders take them at the next start (skillsynth-rt --offsets).

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "domain_options.hpp"
#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/hal/stored_offsets.hpp"
#include "skillsynth/host/dds/controller_client.hpp"
#include "skillsynth/host/dds/status_text.hpp"
#include "skillsynth/proto/ControllerCommand.h"

namespace skillsynth::cli {
namespace {

struct HomeOptions {
  std::string robot;
  std::vector<std::string> joints;
  std::uint32_t domain = 0;
  std::string security;
  double timeout_s = 120.0;
  double lifespan_s = 1.0;
  std::string save_path;
  bool json = false;
};

constexpr std::uint8_t kPhaseDone = 5;  // rt::HomingPhase::kDone

struct JointProgress {
  std::string name;
  std::uint8_t phase = 0;
  double done_after_s = -1.0;  // host time from the command to the status that showed it done
};

nlohmann::json summary(const HomeOptions& o, const host::dds::Status* status,
                       const std::vector<JointProgress>& joints, std::uint32_t mask,
                       const std::string& result, const std::string& reason, double duration_s) {
  nlohmann::json j{{"robot", o.robot},
                   {"result", result},
                   {"reason", reason},
                   {"duration_s", duration_s},
                   {"joints", nlohmann::json::array()}};
  for (std::uint32_t i = 0; i < joints.size(); ++i) {
    if (mask != 0 && ((mask >> i) & 1U) == 0) {
      continue;
    }
    nlohmann::json e{
        {"joint", joints[i].name},
        {"phase", host::dds::homingPhaseName(joints[i].phase)},
        {"done_after_s", joints[i].done_after_s < 0.0 ? nlohmann::json(nullptr)
                                                      : nlohmann::json(joints[i].done_after_s)}};
    if (status != nullptr) {
      e["referenced"] = host::dds::jointReferenced(*status, i);
      e["offset_rad"] = status->reference_offset_rad[i];
    }
    j["joints"].push_back(e);
  }
  if (status != nullptr) {
    j["state"] = host::dds::stateName(status->safety_state);
    j["all_referenced"] = host::dds::allReferenced(*status);
    j["fault"] = host::dds::statusToJson(*status)["fault"];
    j["fault_joint"] = status->fault_code != 0 && status->fault_joint < joints.size()
                           ? nlohmann::json(joints[status->fault_joint].name)
                           : nlohmann::json(nullptr);
  }
  return j;
}

int finish(const HomeOptions& o, const nlohmann::json& j, int code) {
  if (o.json) {
    std::cout << j.dump() << "\n";
  }
  return code;
}

int runHome(const HomeOptions& o) {
  const host::dds::Domain domain(o.domain, o.security);
  host::dds::Reader<host::dds::Status> reader(domain);
  const auto total = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(o.timeout_s));
  const std::int64_t start_ns = host::dds::monotonicNs();
  const std::optional<host::dds::Status> first = host::dds::waitForStatus(
      reader, o.robot, std::min(total, std::chrono::nanoseconds(std::chrono::seconds(10))));
  if (!first) {
    std::cerr << "skillsynth home: no controller '" << o.robot << "' on domain " << o.domain
              << "\n";
    return finish(o, summary(o, nullptr, {}, 0, "failed", "no_controller", 0.0), kExitFailed);
  }
  // Joint names -> mask, in the controller's actuator order.
  const std::vector<std::string> names = host::dds::jointNamesOf(*first);
  std::uint32_t mask = 0;
  for (const std::string& name : o.joints) {
    std::uint32_t found = 32;
    for (std::uint32_t i = 0; i < names.size() && i < 32; ++i) {
      if (names[i] == name) {
        found = i;
      }
    }
    if (found == 32) {
      std::string known;
      for (const std::string& n : names) {
        known += (known.empty() ? "" : ", ") + n;
      }
      std::cerr << "skillsynth home: --joints: '" << name << "' is not a joint of " << o.robot
                << " (" << known << ")\n";
      return kExitBadInput;
    }
    mask |= std::uint32_t{1} << found;
  }
  std::vector<JointProgress> joints(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    joints[i].name = names[i];
  }

  const auto lifespan = std::chrono::milliseconds(static_cast<std::int64_t>(o.lifespan_s * 1000.0));
  const host::dds::CommandResult r = host::dds::sendCommand(
      domain, o.robot, skillsynth_proto_COMMAND_HOME, std::chrono::seconds(10), lifespan, mask);
  const auto elapsed_s = [&] {
    return static_cast<double>(host::dds::monotonicNs() - start_ns) * 1e-9;
  };
  if (!r.acknowledged || !r.accepted) {
    const std::string why = !r.acknowledged ? "not_acknowledged" : r.reason;
    std::cerr << "skillsynth home: home " << (r.acknowledged ? "refused" : "not acknowledged")
              << " by " << o.robot << (r.acknowledged ? ": " + why : std::string()) << "\n";
    if (r.acknowledged && why == "not_allowed_in_state") {
      std::cerr << "  (homing starts from DISABLED; the controller was "
                << host::dds::stateName(r.judged_in_state) << ")\n";
    }
    return finish(
        o, summary(o, r.status ? &*r.status : nullptr, joints, mask, "refused", why, elapsed_s()),
        kExitFailed);
  }
  if (!o.json) {
    std::cerr << "skillsynth home: homing " << o.robot << " ("
              << (mask == 0 ? std::string("every joint with a homing method")
                            : std::to_string(o.joints.size()) + " joints")
              << ")\n";
  }

  // Follow the status until the controller leaves HOMING. The acknowledging
  // status may already show the end of a short homing.
  std::optional<host::dds::Status> last = r.status;
  const auto report = [&](const host::dds::Status& s) {
    for (std::uint32_t i = 0; i < joints.size(); ++i) {
      const std::uint8_t phase = s.homing_phase[i];
      if (phase == joints[i].phase) {
        continue;
      }
      joints[i].phase = phase;
      if (phase == kPhaseDone && joints[i].done_after_s < 0.0) {
        joints[i].done_after_s = elapsed_s();
      }
      if (!o.json && phase != 0) {
        char line[160];
        std::snprintf(line, sizeof line, "  %6.1f s  %-14s %s", elapsed_s(), joints[i].name.c_str(),
                      host::dds::homingPhaseName(phase));
        std::cerr << line;
        if (phase == kPhaseDone) {
          std::fprintf(stderr, " (offset %+.5f rad)", s.reference_offset_rad[i]);
        }
        std::cerr << "\n";
      }
    }
  };
  bool left_homing = false;
  while (!left_homing) {
    if (last) {
      report(*last);
      left_homing = last->safety_state != skillsynth_proto_SAFETY_STATE_HOMING;
      if (left_homing) {
        break;
      }
    }
    const std::int64_t left_ns = start_ns + total.count() - host::dds::monotonicNs();
    if (left_ns <= 0) {
      break;
    }
    std::optional<host::dds::Status> next =
        host::dds::waitForStatus(reader, o.robot, std::chrono::nanoseconds(left_ns));
    if (next) {
      last = next;
    }
  }
  const double duration_s = elapsed_s();
  if (!left_homing) {
    std::cerr << "skillsynth home: still HOMING after " << o.timeout_s << " s\n";
    return finish(
        o, summary(o, last ? &*last : nullptr, joints, mask, "failed", "timeout", duration_s),
        kExitFailed);
  }
  const host::dds::Status& s = *last;
  bool all_asked = true;
  for (std::uint32_t i = 0; i < joints.size(); ++i) {
    const bool asked = mask == 0 ? s.homing_mask >> i & 1U : mask >> i & 1U;
    all_asked = all_asked && (!asked || host::dds::jointReferenced(s, i));
  }
  if (s.safety_state == skillsynth_proto_SAFETY_STATE_DISABLED && all_asked) {
    nlohmann::json j = summary(o, &s, joints, mask, "homed", "", duration_s);
    if (!o.save_path.empty()) {
      hal::StoredOffsets offsets(joints.size());
      for (std::uint32_t i = 0; i < joints.size(); ++i) {
        if (host::dds::jointReferenced(s, i)) {
          offsets[i] = s.reference_offset_rad[i];
        }
      }
      try {
        base::writeFileAtomically(o.save_path, hal::formatStoredOffsets(o.robot, names, offsets));
      } catch (const std::exception& e) {
        std::cerr << "skillsynth home: --save: " << e.what() << "\n";
        j["result"] = "failed";
        j["reason"] = "save_failed";
        return finish(o, j, kExitFailed);
      }
      j["saved"] = o.save_path;
      if (!o.json) {
        std::cerr << "skillsynth home: offsets of the referenced joints written to " << o.save_path
                  << "\n";
      }
    }
    if (!o.json) {
      std::cerr << "skillsynth home: done in " << duration_s << " s; "
                << (host::dds::allReferenced(s) ? "every joint is referenced: enable may follow"
                                                : "joints outside the set are still unreferenced")
                << "\n";
    }
    return finish(o, j, kExitOk);
  }
  const std::string fault = host::dds::statusToJson(s)["fault"].get<std::string>();
  const std::string joint = s.fault_joint < joints.size() ? joints[s.fault_joint].name : "?";
  if (s.fault_code != 0) {
    std::cerr << "skillsynth home: homing ended in " << host::dds::stateName(s.safety_state) << ": "
              << fault << " on " << joint << "\n";
  } else {
    std::cerr << "skillsynth home: homing ended in " << host::dds::stateName(s.safety_state)
              << " before every joint was referenced (disabled?)\n";
  }
  return finish(
      o, summary(o, &s, joints, mask, "failed", s.fault_code != 0 ? fault : "aborted", duration_s),
      kExitFailed);
}

const CommandRegistration kRegistration{
    "home",
    "reference the controller's joints (homing) and wait for the end: exit 0 referenced, 1 "
    "refused or FAULT (the joint named)",
    [](CLI::App& sub) {
      auto o = std::make_shared<HomeOptions>();
      sub.add_option("--robot", o->robot, "robot id of the controller (see `skillsynth status`)")
          ->required();
      sub.add_option("--joints", o->joints,
                     "joints to home, by name (default: every joint with a homing method)")
          ->delimiter(',');
      addDomainOptions(sub, o->domain, o->security);
      sub.add_option("--timeout", o->timeout_s, "seconds to wait for the homing to end")
          ->capture_default_str()
          ->check(CLI::PositiveNumber);
      sub.add_option("--lifespan", o->lifespan_s,
                     "seconds after which the controller must not act on the command")
          ->capture_default_str()
          ->check(CLI::Range(0.001, 10.0));
      sub.add_option("--save", o->save_path,
                     "after homing, write the referenced joints' offsets to FILE (atomically; "
                     "joints with homing.method absolute read them at start: skillsynth-rt "
                     "--offsets FILE)");
      sub.add_flag("--json", o->json, "print one JSON object on stdout");
      return [o] { return runHome(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
