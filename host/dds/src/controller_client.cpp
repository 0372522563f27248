#include "skillsynth/host/dds/controller_client.hpp"

#include <array>
#include <cstring>

#include "skillsynth/proto/ControllerCommand.h"

namespace skillsynth::host::dds {

namespace {

constexpr std::array<std::string_view, 5> kCommandNames = {"enable", "disable", "hold", "estop",
                                                           "reset"};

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

std::optional<Status> waitForStatus(Reader<Status>& reader, const std::string& robot,
                                    std::chrono::nanoseconds timeout,
                                    const std::function<bool(const Status&)>& accept) {
  const std::int64_t deadline_ns = monotonicNs() + timeout.count();
  std::vector<Status> batch;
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

CommandResult sendCommand(const Domain& domain, const std::string& robot, std::uint8_t kind,
                          std::chrono::milliseconds timeout) {
  if (robot.size() >= sizeof(skillsynth_proto_RobotId)) {
    throw std::invalid_argument("robot id '" + robot + "' is too long");
  }
  const std::int64_t start_ns = monotonicNs();
  Reader<Status> status_reader(domain);
  Writer<CommandMsg> writer(domain);
  CommandResult result;
  // Volatile commands reach only readers matched at write time: wait for one.
  if (!writer.waitForReaders(1, timeout)) {
    return result;
  }
  CommandMsg msg{};
  std::memcpy(msg.robot_id, robot.c_str(), robot.size() + 1);
  msg.stamp_ns = monotonicNs();
  msg.sequence_number = static_cast<std::uint64_t>(msg.stamp_ns);
  msg.kind = kind;
  writer.write(msg);
  result.delivered = true;
  result.sequence = msg.sequence_number;
  const auto left = timeout - std::chrono::duration_cast<std::chrono::milliseconds>(
                                  std::chrono::nanoseconds(monotonicNs() - start_ns));
  std::optional<Status> last;
  result.status = waitForStatus(status_reader, robot, std::max(left, std::chrono::milliseconds(0)),
                                [&](const Status& s) {
                                  last = s;
                                  return s.last_command_sequence == msg.sequence_number;
                                });
  result.acknowledged = result.status.has_value();
  if (!result.acknowledged) {
    result.status = last;
  }
  return result;
}

}  // namespace skillsynth::host::dds
