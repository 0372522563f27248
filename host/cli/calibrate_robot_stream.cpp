#include "calibrate_robot_stream.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <sstream>

#include "skillsynth/host/dds/status_text.hpp"

namespace skillsynth::cli {
namespace {

namespace dds = host::dds;

constexpr std::int64_t kSetpointPeriodNs = 20'000'000;  // 50 Hz: the 0.2 s watchdog sees 10

std::string seconds(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

CaptureRobotStream::CaptureRobotStream(const CaptureOptions& o,
                                       const std::vector<std::string>& names)
    : o_(o),
      domain_(o.domain, o.security),
      writer_(domain_),
      status_reader_(domain_),
      state_reader_(domain_) {
  const auto wait =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(o.wait_s));
  const auto status = dds::waitForStatus(status_reader_, o.robot, wait);
  if (!status) {
    throw Failure("no controller status on domain " + std::to_string(o.domain) + " within " +
                  seconds(o.wait_s) + " s (--no-robot: calibrate without commanding the robot)");
  }
  if (status->safety_state == skillsynth_proto_SAFETY_STATE_FAULT ||
      status->safety_state == skillsynth_proto_SAFETY_STATE_ESTOP) {
    throw Failure(std::string("the controller is in ") + dds::stateName(status->safety_state) +
                  " (reset it first)");
  }
  if (dds::jointNamesOf(*status) != names) {
    throw Failure("the controller's joints are not " + o.description + "'s actuators");
  }
  const std::optional<dds::State> now = dds::waitForState(state_reader_, o.robot, wait);
  if (!now || now->joint_count != names.size()) {
    throw Failure("no joint state from the controller");
  }
  commanded_.assign(now->position_rad, now->position_rad + names.size());
  (void)writer_.waitForReaders(1, std::chrono::seconds(2));
  if (o.enable) {
    const dds::CommandResult r = dds::sendCommand(domain_, o.robot, skillsynth_proto_COMMAND_ENABLE,
                                                  std::chrono::seconds(5));
    if (!r.accepted) {
      throw Failure("enable " +
                    (r.acknowledged ? "refused: " + r.reason : std::string("not acknowledged")));
    }
  }
  const auto after = dds::waitForStatus(status_reader_, o.robot, std::chrono::milliseconds(500));
  watch_.emplace(after ? *after : *status);
  if (watch_->latest().safety_state != skillsynth_proto_SAFETY_STATE_ENABLED) {
    std::cerr << "skillsynth calibrate: warning: the controller is "
              << dds::stateName(watch_->latest().safety_state)
              << ": the robot will not show the postures (--enable sends enable)\n";
  }
  std::memcpy(msg_.robot_id, o.robot.c_str(), std::min(o.robot.size(), sizeof(msg_.robot_id) - 1));
  msg_.joint_count = static_cast<std::uint32_t>(names.size());
  msg_.mode = skillsynth_proto_SETPOINT_MODE_POSITION;
  sequence_ = static_cast<std::uint64_t>(dds::monotonicNs() / 1000);
}

void CaptureRobotStream::moveTo(const std::vector<double>& q) {
  from_ = commanded_;
  to_ = q;
  double dq = 0.0;
  for (std::size_t j = 0; j < q.size(); ++j) {
    dq = std::max(dq, std::abs(q[j] - from_[j]));
  }
  // A smoothstep's peak speed is 1.5 x the mean.
  move_ns_ = static_cast<std::int64_t>(std::max(0.3, 1.5 * dq / o_.speed_rad_s) * 1e9);
  move_start_ns_ = dds::monotonicNs();
}

void CaptureRobotStream::tick(std::int64_t now) {
  if (!to_.empty()) {
    const double s = std::clamp(static_cast<double>(now - move_start_ns_) /
                                    static_cast<double>(std::max<std::int64_t>(move_ns_, 1)),
                                0.0, 1.0);
    const double w = s * s * (3.0 - 2.0 * s);
    for (std::size_t j = 0; j < commanded_.size(); ++j) {
      commanded_[j] = from_[j] + w * (to_[j] - from_[j]);
    }
  }
  if (now - last_sent_ns_ >= kSetpointPeriodNs) {
    send(skillsynth_proto_SETPOINT_MODE_POSITION, now);
  }
  statuses_.clear();
  status_reader_.takeAll(statuses_);
  for (const auto& st : statuses_) {
    if (o_.robot.empty() || dds::robotIdOf(st.robot_id) == o_.robot) {
      if (const auto f = watch_->update(st)) {
        throw Failure("the controller left the stream: " + f->reason);
      }
    }
  }
  std::vector<dds::State> drop;
  state_reader_.takeAll(drop);
}

void CaptureRobotStream::finish() {
  send(skillsynth_proto_SETPOINT_MODE_HOLD, dds::monotonicNs());
}

void CaptureRobotStream::send(std::uint8_t mode, std::int64_t now) {
  msg_.mode = mode;
  for (std::size_t j = 0; j < commanded_.size(); ++j) {
    msg_.position_rad[j] = commanded_[j];
  }
  msg_.sequence_number = ++sequence_;
  stamp_ns_ = std::max(now, stamp_ns_ + 1);  // strictly increasing, as the controller needs
  msg_.stamp_ns = stamp_ns_;
  writer_.write(msg_);
  last_sent_ns_ = now;
}

}  // namespace skillsynth::cli
