#include "skillsynth/rt/comms/dds_comms.hpp"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <array>
#include <atomic>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "skillsynth/base/monotonic_clock.hpp"
#include "skillsynth/proto/entity.hpp"
#include "skillsynth/proto/topics.h"
#include "skillsynth/rt/setpoint_validator.hpp"
#include "wire.hpp"

namespace skillsynth::rt {

namespace {

using proto::Entity;

using base::monotonicNs;

/// Samples taken per dds_take call; deserialised into these fixed buffers.
constexpr std::size_t kTakeBatch = 8;
/// Accepted setpoints remembered to stamp JointState.setpoint_received_ns.
constexpr std::size_t kReceivedHistory = 64;

/// The status fields whose change triggers an immediate publication.
struct Significant {
  SafetyState state = SafetyState::kInit;
  FaultCode fault = FaultCode::kNone;
  std::uint32_t fault_joint = 0;
  std::uint64_t last_command_sequence = 0;
  std::uint64_t rejected = 0;
  std::uint64_t commands_rejected = 0;
  bool operator==(const Significant&) const = default;
};

void copyLatency(const LatencySummary& in, skillsynth_proto_LatencySummary& out) noexcept {
  out.p50_us = in.p50_us;
  out.p99_us = in.p99_us;
  out.max_us = in.max_us;
}

}  // namespace

struct DdsComms::Impl {
  Impl(ControllerChannels& ch, const hal::RobotConfig& config, const DdsCommsOptions& opts)
      : channels(ch),
        robot(config.name),
        limits(setpointLimitsFrom(config)),
        options(opts),
        period_ns(config.period_ns) {
    if (options.state_decimation == 0) {
      throw std::invalid_argument("DDS comms: state decimation must be >= 1");
    }
    if (!(options.status_rate_hz > 0.0)) {
      throw std::invalid_argument("DDS comms: status rate must be > 0 Hz");
    }
    if (options.poll_period_ns <= 0) {
      throw std::invalid_argument("DDS comms: poll period must be > 0");
    }
    if (robot.size() >= sizeof(skillsynth_proto_RobotId)) {
      throw std::invalid_argument("DDS comms: robot name '" + robot + "' longer than " +
                                  std::to_string(sizeof(skillsynth_proto_RobotId) - 1));
    }
    status_msg = skillsynth_proto_ControllerStatus{};
    wire::copyText(status_msg.robot_id, robot);
    status_msg.period_ns = period_ns;
    status_msg.joint_count = limits.joint_count;
    for (std::size_t i = 0; i < config.actuators.size(); ++i) {
      wire::copyText(status_msg.joint_names[i], config.actuators[i].name);
    }
    status_period_ns = static_cast<std::int64_t>(1e9 / options.status_rate_hz);
  }

  void createEntities();
  void run() noexcept;
  void takeSetpoints() noexcept;
  void takeCommands() noexcept;
  void drainStates() noexcept;
  void maybePublishStatus(std::int64_t now_ns) noexcept;
  void reject(SetpointVerdict verdict) noexcept;
  [[nodiscard]] std::int64_t receivedNs(std::uint64_t sequence) const noexcept;

  ControllerChannels& channels;
  const std::string robot;
  const SetpointLimits limits;
  const DdsCommsOptions options;
  const std::int64_t period_ns;
  std::int64_t status_period_ns = 100'000'000;

  Entity participant;
  Entity setpoint_reader;
  Entity command_reader;
  Entity state_writer;
  Entity status_writer;
  Entity waitset;
  Entity guard;
  std::thread thread;
  std::atomic<bool> stop_requested{false};

  // Counters: written by the comms thread, read by any.
  std::atomic<std::uint64_t> setpoints_received{0};
  std::atomic<std::uint64_t> setpoints_accepted{0};
  std::atomic<std::uint64_t> setpoints_rejected{0};
  std::atomic<std::uint64_t> commands_received{0};
  std::atomic<std::uint64_t> commands_rejected{0};
  std::atomic<std::uint64_t> states_published{0};
  std::atomic<std::uint64_t> statuses_published{0};

  // Comms thread only.
  std::uint64_t last_sequence = 0;
  std::uint64_t rejected_non_finite = 0;
  std::uint64_t rejected_joint_count = 0;
  std::uint64_t rejected_limit = 0;
  std::uint64_t rejected_sequence = 0;
  std::uint64_t rejected_other = 0;
  SetpointVerdict last_rejection = SetpointVerdict::kOk;
  std::uint64_t last_command_sequence_received = 0;
  std::int64_t last_command_received_ns = 0;
  std::array<std::uint64_t, kReceivedHistory> received_sequence{};
  std::array<std::int64_t, kReceivedHistory> received_ns{};
  std::size_t received_next = 0;
  std::uint64_t state_counter = 0;
  StatusSnapshot snapshot{};
  Significant last_significant{};
  bool status_published_once = false;
  std::int64_t last_status_ns = 0;
  std::array<skillsynth_proto_JointSetpoint, kTakeBatch> setpoint_buf{};
  std::array<skillsynth_proto_ControllerCommand, kTakeBatch> command_buf{};
  skillsynth_proto_JointState state_msg{};
  skillsynth_proto_ControllerStatus status_msg{};
};

void DdsComms::Impl::createEntities() {
  participant =
      Entity(dds_create_participant(options.domain_id, nullptr, nullptr), "dds_create_participant");
  const dds_entity_t pp = participant.get();
  const dds_entity_t setpoint_topic =
      proto::checkDds(dds_create_topic(pp, &skillsynth_proto_JointSetpoint_desc,
                                       SKILLSYNTH_TOPIC_SETPOINT, nullptr, nullptr),
                      "dds_create_topic(" SKILLSYNTH_TOPIC_SETPOINT ")");
  const dds_entity_t command_topic =
      proto::checkDds(dds_create_topic(pp, &skillsynth_proto_ControllerCommand_desc,
                                       SKILLSYNTH_TOPIC_COMMAND, nullptr, nullptr),
                      "dds_create_topic(" SKILLSYNTH_TOPIC_COMMAND ")");
  const dds_entity_t state_topic =
      proto::checkDds(dds_create_topic(pp, &skillsynth_proto_JointState_desc,
                                       SKILLSYNTH_TOPIC_STATE, nullptr, nullptr),
                      "dds_create_topic(" SKILLSYNTH_TOPIC_STATE ")");
  const dds_entity_t status_topic =
      proto::checkDds(dds_create_topic(pp, &skillsynth_proto_ControllerStatus_desc,
                                       SKILLSYNTH_TOPIC_STATUS, nullptr, nullptr),
                      "dds_create_topic(" SKILLSYNTH_TOPIC_STATUS ")");

  {
    const proto::Qos qos(skillsynth_create_qos(SKILLSYNTH_QOS_SETPOINT));
    setpoint_reader = Entity(dds_create_reader(pp, setpoint_topic, qos.get(), nullptr),
                             "dds_create_reader(setpoint)");
  }
  {
    const proto::Qos qos(skillsynth_create_qos(SKILLSYNTH_QOS_COMMAND));
    command_reader = Entity(dds_create_reader(pp, command_topic, qos.get(), nullptr),
                            "dds_create_reader(command)");
  }
  {
    const proto::Qos qos(skillsynth_create_qos(SKILLSYNTH_QOS_STATE_WRITER));
    state_writer =
        Entity(dds_create_writer(pp, state_topic, qos.get(), nullptr), "dds_create_writer(state)");
  }
  {
    const proto::Qos qos(skillsynth_create_qos(SKILLSYNTH_QOS_STATUS));
    status_writer = Entity(dds_create_writer(pp, status_topic, qos.get(), nullptr),
                           "dds_create_writer(status)");
  }
  waitset = Entity(dds_create_waitset(pp), "dds_create_waitset");
  guard = Entity(dds_create_guardcondition(pp), "dds_create_guardcondition");
  const dds_entity_t setpoint_cond = proto::checkDds(
      dds_create_readcondition(setpoint_reader.get(), DDS_ANY_STATE), "dds_create_readcondition");
  const dds_entity_t command_cond = proto::checkDds(
      dds_create_readcondition(command_reader.get(), DDS_ANY_STATE), "dds_create_readcondition");
  proto::checkDds(dds_waitset_attach(waitset.get(), setpoint_cond, setpoint_cond),
                  "dds_waitset_attach");
  proto::checkDds(dds_waitset_attach(waitset.get(), command_cond, command_cond),
                  "dds_waitset_attach");
  proto::checkDds(dds_waitset_attach(waitset.get(), guard.get(), guard.get()),
                  "dds_waitset_attach");
}

void DdsComms::Impl::run() noexcept {
  // The comms thread must never compete with the RT loop: force SCHED_OTHER
  // even when the creating thread was already real-time.
  sched_param param{};
  param.sched_priority = 0;
  (void)pthread_setschedparam(pthread_self(), SCHED_OTHER, &param);
  (void)pthread_setname_np(pthread_self(), "ss-dds-comms");

  while (!stop_requested.load(std::memory_order_acquire)) {
    std::array<dds_attach_t, 4> triggered{};
    (void)dds_waitset_wait(waitset.get(), triggered.data(), triggered.size(),
                           static_cast<dds_duration_t>(options.poll_period_ns));
    // Take unconditionally: cheap when empty, and no trigger can be missed.
    takeSetpoints();
    takeCommands();
    drainStates();
    maybePublishStatus(monotonicNs());
  }
}

void DdsComms::Impl::reject(SetpointVerdict verdict) noexcept {
  switch (verdict) {
    case SetpointVerdict::kNotFinite:
      ++rejected_non_finite;
      break;
    case SetpointVerdict::kJointCount:
      ++rejected_joint_count;
      break;
    case SetpointVerdict::kPositionLimit:
    case SetpointVerdict::kVelocityLimit:
      ++rejected_limit;
      break;
    case SetpointVerdict::kStaleSequence:
      ++rejected_sequence;
      break;
    default:
      ++rejected_other;
      break;
  }
  last_rejection = verdict;
  setpoints_rejected.fetch_add(1, std::memory_order_relaxed);
}

void DdsComms::Impl::takeSetpoints() noexcept {
  for (;;) {
    std::array<void*, kTakeBatch> ptrs{};
    std::array<dds_sample_info_t, kTakeBatch> infos{};
    for (std::size_t i = 0; i < kTakeBatch; ++i) {
      ptrs[i] = &setpoint_buf[i];
    }
    const dds_return_t n =
        dds_take(setpoint_reader.get(), ptrs.data(), infos.data(), kTakeBatch, kTakeBatch);
    if (n <= 0) {
      return;
    }
    const std::int64_t now_ns = monotonicNs();
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) {
        continue;  // instance disposed/unregistered: a host went away
      }
      const skillsynth_proto_JointSetpoint& sample = setpoint_buf[i];
      if (!wire::addressesRobot(sample.robot_id, robot)) {
        continue;  // another controller's stream
      }
      setpoints_received.fetch_add(1, std::memory_order_relaxed);
      Setpoint setpoint;
      wire::fromWire(sample, setpoint);
      const SetpointVerdict verdict = validateSetpoint(setpoint, limits, last_sequence);
      if (verdict != SetpointVerdict::kOk) {
        reject(verdict);
        continue;
      }
      last_sequence = setpoint.sequence;
      channels.setpoints.write(setpoint);
      received_sequence[received_next] = setpoint.sequence;
      received_ns[received_next] = now_ns;
      received_next = (received_next + 1) % kReceivedHistory;
      setpoints_accepted.fetch_add(1, std::memory_order_relaxed);
    }
    if (static_cast<std::size_t>(n) < kTakeBatch) {
      return;
    }
  }
}

void DdsComms::Impl::takeCommands() noexcept {
  for (;;) {
    std::array<void*, kTakeBatch> ptrs{};
    std::array<dds_sample_info_t, kTakeBatch> infos{};
    for (std::size_t i = 0; i < kTakeBatch; ++i) {
      ptrs[i] = &command_buf[i];
    }
    const dds_return_t n =
        dds_take(command_reader.get(), ptrs.data(), infos.data(), kTakeBatch, kTakeBatch);
    if (n <= 0) {
      return;
    }
    const std::int64_t now_ns = monotonicNs();
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data || !wire::addressesRobot(command_buf[i].robot_id, robot)) {
        continue;
      }
      commands_received.fetch_add(1, std::memory_order_relaxed);
      Command command;
      if (!wire::fromWire(command_buf[i], command) || command.sequence == 0 ||
          !channels.commands.tryPush(command)) {
        commands_rejected.fetch_add(1, std::memory_order_relaxed);
        continue;
      }
      last_command_sequence_received = command.sequence;
      last_command_received_ns = now_ns;
    }
    if (static_cast<std::size_t>(n) < kTakeBatch) {
      return;
    }
  }
}

std::int64_t DdsComms::Impl::receivedNs(std::uint64_t sequence) const noexcept {
  if (sequence == 0) {
    return 0;
  }
  for (std::size_t i = 0; i < kReceivedHistory; ++i) {
    if (received_sequence[i] == sequence) {
      return received_ns[i];
    }
  }
  return 0;
}

void DdsComms::Impl::drainStates() noexcept {
  StateSample sample;
  while (channels.states.tryPop(sample)) {
    if (state_counter++ % options.state_decimation != 0) {
      continue;
    }
    wire::toWire(sample, robot, receivedNs(sample.setpoint_sequence), state_msg);
    if (dds_write(state_writer.get(), &state_msg) >= 0) {
      states_published.fetch_add(1, std::memory_order_relaxed);
    }
  }
}

void DdsComms::Impl::maybePublishStatus(std::int64_t now_ns) noexcept {
  (void)channels.status.read(snapshot);  // keeps the previous one when nothing new
  const Significant significant{
      snapshot.state,
      snapshot.fault,
      snapshot.fault_joint,
      snapshot.last_command_sequence,
      setpoints_rejected.load(std::memory_order_relaxed),
      commands_rejected.load(std::memory_order_relaxed),
  };
  const bool changed = !(significant == last_significant);
  if (status_published_once && !changed && now_ns - last_status_ns < status_period_ns) {
    return;
  }
  skillsynth_proto_ControllerStatus& m = status_msg;
  m.publication = statuses_published.load(std::memory_order_relaxed) + 1;
  m.stamp_ns = now_ns;
  m.cycles = snapshot.cycles;
  m.safety_state = static_cast<std::uint8_t>(snapshot.state);
  wire::copyText(m.safety_state_text, toString(snapshot.state));
  m.fault_code = static_cast<std::uint8_t>(snapshot.fault);
  wire::copyText(m.fault_text, toString(snapshot.fault));
  m.fault_joint = snapshot.fault_joint;
  m.overruns = snapshot.overruns;
  m.setpoint_age_ns = snapshot.setpoint_age_ns;
  m.setpoints_received = setpoints_received.load(std::memory_order_relaxed);
  m.setpoints_applied = snapshot.setpoints_applied;
  m.setpoints_rejected = significant.rejected;
  m.rejected_non_finite = rejected_non_finite;
  m.rejected_joint_count = rejected_joint_count;
  m.rejected_limit = rejected_limit;
  m.rejected_sequence = rejected_sequence;
  m.rejected_other = rejected_other;
  wire::copyText(m.last_rejection, last_rejection == SetpointVerdict::kOk
                                       ? std::string_view{}
                                       : toString(last_rejection));
  dds_requested_deadline_missed_status_t deadline{};
  if (dds_get_requested_deadline_missed_status(setpoint_reader.get(), &deadline) >= 0) {
    m.setpoint_deadline_missed += deadline.total_count_change;
  }
  m.last_command_sequence = snapshot.last_command_sequence;
  m.last_command_received_ns = last_command_received_ns;
  m.commands_rejected = significant.commands_rejected;
  m.state_samples_dropped = snapshot.state_samples_dropped;
  copyLatency(snapshot.wakeup, m.wakeup);
  copyLatency(snapshot.compute, m.compute);
  if (dds_write(status_writer.get(), &m) >= 0) {
    statuses_published.fetch_add(1, std::memory_order_relaxed);
  }
  last_significant = significant;
  status_published_once = true;
  last_status_ns = now_ns;
}

DdsComms::DdsComms(ControllerChannels& channels, const hal::RobotConfig& config,
                   const DdsCommsOptions& options)
    : impl_(std::make_unique<Impl>(channels, config, options)) {}

DdsComms::~DdsComms() {
  stop();
}

void DdsComms::start() {
  if (impl_->thread.joinable()) {
    return;
  }
  impl_->createEntities();
  impl_->stop_requested.store(false, std::memory_order_release);
  impl_->thread = std::thread([impl = impl_.get()] { impl->run(); });
}

void DdsComms::stop() noexcept {
  if (impl_ == nullptr) {
    return;
  }
  if (impl_->thread.joinable()) {
    impl_->stop_requested.store(true, std::memory_order_release);
    (void)dds_set_guardcondition(impl_->guard.get(), true);
    impl_->thread.join();
  }
  // Children first (a participant's deletion would delete them anyway, but
  // then their handles would dangle in the Entity objects).
  impl_->guard.reset();
  impl_->waitset.reset();
  impl_->status_writer.reset();
  impl_->state_writer.reset();
  impl_->command_reader.reset();
  impl_->setpoint_reader.reset();
  impl_->participant.reset();
}

DdsCommsCounters DdsComms::counters() const noexcept {
  DdsCommsCounters c;
  c.setpoints_received = impl_->setpoints_received.load(std::memory_order_relaxed);
  c.setpoints_accepted = impl_->setpoints_accepted.load(std::memory_order_relaxed);
  c.setpoints_rejected = impl_->setpoints_rejected.load(std::memory_order_relaxed);
  c.commands_received = impl_->commands_received.load(std::memory_order_relaxed);
  c.commands_rejected = impl_->commands_rejected.load(std::memory_order_relaxed);
  c.states_published = impl_->states_published.load(std::memory_order_relaxed);
  c.statuses_published = impl_->statuses_published.load(std::memory_order_relaxed);
  return c;
}

}  // namespace skillsynth::rt
