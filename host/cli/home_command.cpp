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
#include "skillsynth/host/dds/homing_watch.hpp"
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

nlohmann::json summary(const HomeOptions& o, const host::dds::Status* status,
                       const std::vector<host::dds::JointHoming>& joints, std::uint32_t mask,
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

/// One line per phase change, with the offset when a joint is done.
void printPhaseChanges(const host::dds::HomingWatch& watch,
                       const std::vector<std::uint32_t>& changed, const host::dds::Status& s,
                       double elapsed_s) {
  for (const std::uint32_t i : changed) {
    const host::dds::JointHoming& j = watch.joints()[i];
    if (j.phase == 0) {
      continue;
    }
    char line[160];
    std::snprintf(line, sizeof line, "  %6.1f s  %-14s %s", elapsed_s, j.name.c_str(),
                  host::dds::homingPhaseName(j.phase));
    std::cerr << line;
    if (j.phase == host::dds::kHomingPhaseDone) {
      std::fprintf(stderr, " (offset %+.5f rad)", s.reference_offset_rad[i]);
    }
    std::cerr << "\n";
  }
}

/// A monotonic clock from the moment `home` started.
class SinceStart {
 public:
  SinceStart() : start_ns_(host::dds::monotonicNs()) {}
  [[nodiscard]] double seconds() const {
    return static_cast<double>(host::dds::monotonicNs() - start_ns_) * 1e-9;
  }
  [[nodiscard]] std::int64_t startNs() const noexcept { return start_ns_; }

 private:
  std::int64_t start_ns_;
};

/// Follows the status until the controller leaves HOMING or the timeout
/// (`total` from the start) passes; the acknowledging status `last` may
/// already show the end of a short homing. Returns whether it left HOMING;
/// `last` is the latest status seen.
bool followHoming(const HomeOptions& o, host::dds::Reader<host::dds::Status>& reader,
                  const SinceStart& clock, std::chrono::nanoseconds total,
                  host::dds::HomingWatch& watch, std::optional<host::dds::Status>& last) {
  while (true) {
    if (last) {
      const std::vector<std::uint32_t> changed = watch.update(*last, clock.seconds());
      if (!o.json) {
        printPhaseChanges(watch, changed, *last, clock.seconds());
      }
      if (last->safety_state != skillsynth_proto_SAFETY_STATE_HOMING) {
        return true;
      }
    }
    const std::int64_t left_ns = clock.startNs() + total.count() - host::dds::monotonicNs();
    if (left_ns <= 0) {
      return false;
    }
    if (std::optional<host::dds::Status> next =
            host::dds::waitForStatus(reader, o.robot, std::chrono::nanoseconds(left_ns))) {
      last = next;
    }
  }
}

/// --save: the offsets of every referenced joint, written atomically.
/// Returns false (said) when the file cannot be written.
bool saveOffsets(const HomeOptions& o, const host::dds::Status& s,
                 const std::vector<std::string>& names) {
  hal::StoredOffsets offsets(names.size());
  for (std::uint32_t i = 0; i < names.size(); ++i) {
    if (host::dds::jointReferenced(s, i)) {
      offsets[i] = s.reference_offset_rad[i];
    }
  }
  try {
    base::writeFileAtomically(o.save_path, hal::formatStoredOffsets(o.robot, names, offsets));
  } catch (const std::exception& e) {
    std::cerr << "skillsynth home: --save: " << e.what() << "\n";
    return false;
  }
  if (!o.json) {
    std::cerr << "skillsynth home: offsets of the referenced joints written to " << o.save_path
              << "\n";
  }
  return true;
}

int refused(const HomeOptions& o, const host::dds::CommandResult& r,
            const host::dds::HomingWatch& watch, std::uint32_t mask, double elapsed_s) {
  const std::string why = !r.acknowledged ? "not_acknowledged" : r.reason;
  std::cerr << "skillsynth home: home " << (r.acknowledged ? "refused" : "not acknowledged")
            << " by " << o.robot << (r.acknowledged ? ": " + why : std::string()) << "\n";
  if (r.acknowledged && why == "not_allowed_in_state") {
    std::cerr << "  (homing starts from DISABLED; the controller was "
              << host::dds::stateName(r.judged_in_state) << ")\n";
  }
  return finish(
      o,
      summary(o, r.status ? &*r.status : nullptr, watch.joints(), mask, "refused", why, elapsed_s),
      kExitFailed);
}

/// The end of a homing that left HOMING: homed (and --save) or why not.
int concluded(const HomeOptions& o, const host::dds::Status& s,
              const std::vector<std::string>& names, const host::dds::HomingWatch& watch,
              std::uint32_t mask, double duration_s) {
  const std::vector<host::dds::JointHoming>& joints = watch.joints();
  if (s.safety_state == skillsynth_proto_SAFETY_STATE_DISABLED &&
      host::dds::everyAskedJointReferenced(s, mask)) {
    nlohmann::json j = summary(o, &s, joints, mask, "homed", "", duration_s);
    if (!o.save_path.empty()) {
      if (!saveOffsets(o, s, names)) {
        j["result"] = "failed";
        j["reason"] = "save_failed";
        return finish(o, j, kExitFailed);
      }
      j["saved"] = o.save_path;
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

int runHome(const HomeOptions& o) {
  const host::dds::Domain domain(o.domain, o.security);
  host::dds::Reader<host::dds::Status> reader(domain);
  const auto total = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(o.timeout_s));
  const SinceStart clock;
  const std::optional<host::dds::Status> first = host::dds::waitForStatus(
      reader, o.robot, std::min(total, std::chrono::nanoseconds(std::chrono::seconds(10))));
  if (!first) {
    std::cerr << "skillsynth home: no controller '" << o.robot << "' on domain " << o.domain
              << "\n";
    return finish(o, summary(o, nullptr, {}, 0, "failed", "no_controller", 0.0), kExitFailed);
  }
  const std::vector<std::string> names = host::dds::jointNamesOf(*first);
  std::uint32_t mask = 0;
  try {
    mask = host::dds::homingMask(names, o.joints, o.robot);
  } catch (const std::invalid_argument& e) {
    std::cerr << "skillsynth home: --joints: " << e.what() << "\n";
    return kExitBadInput;
  }
  host::dds::HomingWatch watch(names);

  const auto lifespan = std::chrono::milliseconds(static_cast<std::int64_t>(o.lifespan_s * 1000.0));
  const host::dds::CommandResult r = host::dds::sendCommand(
      domain, o.robot, skillsynth_proto_COMMAND_HOME, std::chrono::seconds(10), lifespan, mask);
  if (!r.acknowledged || !r.accepted) {
    return refused(o, r, watch, mask, clock.seconds());
  }
  if (!o.json) {
    std::cerr << "skillsynth home: homing " << o.robot << " ("
              << (mask == 0 ? std::string("every joint with a homing method")
                            : std::to_string(o.joints.size()) + " joints")
              << ")\n";
  }
  std::optional<host::dds::Status> last = r.status;
  const bool left_homing = followHoming(o, reader, clock, total, watch, last);
  const double duration_s = clock.seconds();
  if (!left_homing) {
    std::cerr << "skillsynth home: still HOMING after " << o.timeout_s << " s\n";
    return finish(
        o,
        summary(o, last ? &*last : nullptr, watch.joints(), mask, "failed", "timeout", duration_s),
        kExitFailed);
  }
  return concluded(o, *last, names, watch, mask, duration_s);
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
