#include "skillsynth/host/dds/controller_client.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>

#include "skillsynth/proto/ControllerCommand.h"

namespace skillsynth::host::dds {

namespace {

// Index = wire kind (proto/idl/ControllerCommand.idl COMMAND_*).
constexpr std::array<std::string_view, 6> kCommandNames = {"enable", "disable", "hold",
                                                           "estop",  "reset",   "home"};

}  // namespace

std::optional<std::uint8_t> commandKindFromName(std::string_view name) {
  for (std::size_t i = 0; i < kCommandNames.size(); ++i) {
    if (kCommandNames[i] == name) {
      return static_cast<std::uint8_t>(i);
    }
  }
  return std::nullopt;
}

std::string_view commandName(std::uint8_t kind) noexcept {
  return kind < kCommandNames.size() ? kCommandNames[kind] : std::string_view("unknown");
}

std::string robotIdOf(const char* wire_id) {
  return {wire_id, ::strnlen(wire_id, sizeof(skillsynth_proto_RobotId))};
}

namespace {

// The newest sample from `robot` ("" any) that `accept` takes, waiting up to
// `timeout` for one; the statuses' and the states' wait alike.
template <typename T>
std::optional<T> waitForSample(Reader<T>& reader, const std::string& robot,
                               std::chrono::nanoseconds timeout,
                               const std::function<bool(const T&)>& accept) {
  const std::int64_t deadline_ns = monotonicNs() + timeout.count();
  std::vector<T> batch;
  for (;;) {
    batch.clear();
    reader.takeAll(batch);
    for (auto it = batch.rbegin(); it != batch.rend(); ++it) {
      if ((robot.empty() || robotIdOf(it->robot_id) == robot) && (!accept || accept(*it))) {
        return *it;
      }
    }
    const std::int64_t left_ns = deadline_ns - monotonicNs();
    if (left_ns <= 0) {
      return std::nullopt;
    }
    (void)reader.wait(std::chrono::nanoseconds(left_ns));
  }
}

}  // namespace

std::optional<Status> waitForStatus(Reader<Status>& reader, const std::string& robot,
                                    std::chrono::nanoseconds timeout,
                                    const std::function<bool(const Status&)>& accept) {
  return waitForSample(reader, robot, timeout, accept);
}

std::optional<State> waitForState(Reader<State>& reader, const std::string& robot,
                                  std::chrono::nanoseconds timeout) {
  return waitForSample<State>(reader, robot, timeout, {});
}

std::optional<skillsynth_proto_CommandResult> findCommandResult(const Status& status,
                                                                std::uint64_t sequence) noexcept {
  for (const skillsynth_proto_CommandResult& r : status.command_results) {
    if (r.sequence_number == sequence && sequence != 0) {
      return r;
    }
  }
  return std::nullopt;
}

CommandResult sendCommand(const Domain& domain, const std::string& robot, std::uint8_t kind,
                          std::chrono::milliseconds timeout, std::chrono::milliseconds lifespan,
                          std::uint32_t joint_mask) {
  if (robot.size() >= sizeof(skillsynth_proto_RobotId)) {
    throw std::invalid_argument("robot id '" + robot + "' is too long");
  }
  const std::int64_t start_ns = monotonicNs();
  const auto left = [&] {
    return std::max(
        std::chrono::nanoseconds(0),
        std::chrono::nanoseconds(timeout) - std::chrono::nanoseconds(monotonicNs() - start_ns));
  };
  Reader<Status> status_reader(domain);
  Writer<CommandMsg> writer(domain);
  CommandResult result;
  // Volatile commands reach only readers matched at write time: wait for one.
  if (!writer.waitForReaders(1, timeout)) {
    return result;
  }
  // The controller's clock: its status (transient-local, so the last one
  // arrives at once). Without one the command carries no lifespan, which
  // the controller accepts for an estop only.
  std::optional<Status> last = waitForStatus(status_reader, robot, left());
  const std::int64_t status_seen_ns = monotonicNs();
  CommandMsg msg{};
  std::memcpy(msg.robot_id, robot.c_str(), robot.size() + 1);
  msg.stamp_ns = monotonicNs();
  if (last) {
    // The status was published before it was seen: its stamp plus the time
    // since is at most the controller's now, so the lifespan errs early.
    const std::int64_t since_ns = msg.stamp_ns - status_seen_ns;
    msg.valid_until_ns = last->stamp_ns + since_ns +
                         std::chrono::duration_cast<std::chrono::nanoseconds>(lifespan).count();
  }
  msg.sequence_number = static_cast<std::uint64_t>(msg.stamp_ns);
  msg.kind = kind;
  msg.joint_mask = joint_mask;
  writer.write(msg);
  result.delivered = true;
  result.sequence = msg.sequence_number;
  result.valid_until_ns = msg.valid_until_ns;
  std::optional<skillsynth_proto_CommandResult> found;
  result.status = waitForStatus(status_reader, robot, left(), [&](const Status& s) {
    last = s;
    found = findCommandResult(s, msg.sequence_number);
    return found.has_value();
  });
  result.acknowledged = found.has_value();
  if (!result.acknowledged) {
    result.status = last;
    return result;
  }
  result.accepted = found->result == skillsynth_proto_COMMAND_ACCEPTED;
  result.reason = {found->reason, ::strnlen(found->reason, sizeof(found->reason))};
  result.judged_in_state = found->safety_state;
  return result;
}

}  // namespace skillsynth::host::dds
