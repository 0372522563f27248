#include "skillsynth/host/dds/stream_watch.hpp"

#include <string>
#include <vector>

#include "skillsynth/host/dds/controller_client.hpp"
#include "skillsynth/host/dds/status_text.hpp"

namespace skillsynth::host::dds {

namespace {

std::string textOf(const char* wire, std::size_t size) {
  std::size_t n = 0;
  while (n < size && wire[n] != '\0') {
    ++n;
  }
  return std::string(wire, n);
}

std::string faultText(const Status& s) {
  std::string out = textOf(s.fault_text, sizeof s.fault_text);
  if (out.empty()) {
    out = "code " + std::to_string(s.fault_code);
  }
  const std::vector<std::string> names = jointNamesOf(s);
  if (s.fault_joint < names.size()) {
    out += " on joint " + std::to_string(s.fault_joint) + " (" + names[s.fault_joint] + ")";
  }
  return out;
}

}  // namespace

StreamWatch::StreamWatch(const Status& before)
    : latest_(before), rejected_baseline_(before.setpoints_rejected) {}

std::uint64_t StreamWatch::rejected() const noexcept {
  return latest_.setpoints_rejected > rejected_baseline_
             ? latest_.setpoints_rejected - rejected_baseline_
             : 0;
}

std::optional<StreamFailure> StreamWatch::update(const Status& status) {
  latest_ = status;
  if (failure_) {
    return failure_;
  }
  switch (status.safety_state) {
    case skillsynth_proto_SAFETY_STATE_FAULT:
      failure_ = StreamFailure{"fault", "controller FAULT: " + faultText(status)};
      return failure_;
    case skillsynth_proto_SAFETY_STATE_ESTOP:
      failure_ = StreamFailure{"estop", "controller in ESTOP"};
      return failure_;
    case skillsynth_proto_SAFETY_STATE_ENABLED:
      enabled_seen_ = true;
      break;
    case skillsynth_proto_SAFETY_STATE_HOLD:
      if (enabled_seen_ && !ended_) {
        failure_ = StreamFailure{"hold",
                                 "controller went to HOLD while streaming (setpoints late or an "
                                 "operator hold)"};
        return failure_;
      }
      break;
    default:
      break;
  }
  if (rejected() > 0) {
    const std::string last = textOf(status.last_rejection, sizeof status.last_rejection);
    failure_ = StreamFailure{"rejected", std::to_string(rejected()) +
                                             " setpoint(s) rejected by the controller" +
                                             (last.empty() ? std::string() : ": " + last)};
  }
  return failure_;
}

std::optional<StreamFailure> StreamWatch::updateAfterEnd(const Status& status) {
  ended_ = true;
  return update(status);
}

std::optional<StreamFailure> StreamWatch::updateFrom(const std::vector<Status>& statuses,
                                                     const std::string& robot, bool ended) {
  for (const Status& s : statuses) {
    if (robot.empty() || robotIdOf(s.robot_id) == robot) {
      (void)(ended ? updateAfterEnd(s) : update(s));
    }
  }
  return failure_;
}

std::optional<StreamFailure> StreamWatch::notFollowed() const {
  if (enabled_seen_ || failure_) {
    return std::nullopt;
  }
  const std::string state = textOf(latest_.safety_state_text, sizeof latest_.safety_state_text);
  return StreamFailure{"not_followed", "the controller never followed the stream (it stayed " +
                                           (state.empty() ? std::string("not ENABLED") : state) +
                                           "); enable it first: skillsynth command enable"};
}

}  // namespace skillsynth::host::dds
