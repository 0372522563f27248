// DdsComms: the entities, the comms thread and the setpoint thread, the
// public API (dds_comms_impl.hpp says where the rest is).

#include <pthread.h>
#include <sched.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include "dds_comms_impl.hpp"
#include "skillsynth/base/monotonic_clock.hpp"
#include "skillsynth/proto/setpoint_partition.hpp"
#include "skillsynth/proto/topics.h"
#include "skillsynth/rt/setpoint_validator.hpp"
#include "wire.hpp"

namespace skillsynth::rt {

using base::monotonicNs;
using proto::Entity;

namespace {

bool setpointFilter(const void* sample, const dds_sample_info_t* info, void* arg) {
  return static_cast<comms::IngressGate*>(arg)->admitSetpoint(
      *static_cast<const skillsynth_proto_JointSetpoint*>(sample), info->publication_handle,
      monotonicNs());
}

bool commandFilter(const void* sample, const dds_sample_info_t* info, void* arg) {
  return static_cast<comms::IngressGate*>(arg)->admitCommand(
      *static_cast<const skillsynth_proto_ControllerCommand*>(sample), info->publication_handle,
      monotonicNs());
}

const DdsCommsOptions& checked(const DdsCommsOptions& options) {
  if (options.state_decimation == 0) {
    throw std::invalid_argument("DDS comms: state decimation must be >= 1");
  }
  if (!(options.status_rate_hz > 0.0)) {
    throw std::invalid_argument("DDS comms: status rate must be > 0 Hz");
  }
  if (!(options.setpoint_rate_hz > 0.0) || !(options.command_rate_hz > 0.0) ||
      options.setpoint_burst == 0 || options.command_burst == 0) {
    throw std::invalid_argument("DDS comms: rate limits must be > 0");
  }
  if (options.poll_period_ns <= 0) {
    throw std::invalid_argument("DDS comms: poll period must be > 0");
  }
  if (options.receive_priority < 0 || options.receive_priority > 99) {
    throw std::invalid_argument("DDS comms: receive thread priority must be 0..99");
  }
  return options;
}

}  // namespace

DdsComms::Impl::Impl(ControllerChannels& ch, const hal::RobotConfig& config,
                     const DdsCommsOptions& opts)
    : channels(ch),
      robot(config.name),
      limits(setpointLimitsFrom(config)),
      options(checked(opts)),
      period_ns(config.period_ns),
      gate(config.name, limits,
           comms::IngressRates{
               comms::RateLimit::of(options.setpoint_rate_hz, options.setpoint_burst),
               comms::RateLimit::of(options.command_rate_hz, options.command_burst)}) {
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

void DdsComms::Impl::createEntities() {
  participant = std::make_unique<proto::Participant>(options.domain_id, options.security_dir);
  const dds_entity_t pp = participant->get();
  setpoint_topic = proto::checkDds(dds_create_topic(pp, &skillsynth_proto_JointSetpoint_desc,
                                                    SKILLSYNTH_TOPIC_SETPOINT, nullptr, nullptr),
                                   "dds_create_topic(" SKILLSYNTH_TOPIC_SETPOINT ")");
  const dds_entity_t command_topic =
      proto::checkDds(dds_create_topic(pp, &skillsynth_proto_ControllerCommand_desc,
                                       SKILLSYNTH_TOPIC_COMMAND, nullptr, nullptr),
                      "dds_create_topic(" SKILLSYNTH_TOPIC_COMMAND ")");
  // The filters run before a sample enters a reader's history (the topics
  // are this participant's own, used by these readers only; set before the
  // readers exist, as Cyclone requires).
  dds_topic_filter filter{};
  filter.mode = DDS_TOPIC_FILTER_SAMPLE_SAMPLEINFO_ARG;
  filter.arg = &gate;
  filter.f.sample_sampleinfo_arg = setpointFilter;
  proto::checkDds(dds_set_topic_filter_extended(setpoint_topic, &filter),
                  "dds_set_topic_filter_extended(setpoint)");
  filter.f.sample_sampleinfo_arg = commandFilter;
  proto::checkDds(dds_set_topic_filter_extended(command_topic, &filter),
                  "dds_set_topic_filter_extended(command)");
  const dds_entity_t state_topic =
      proto::checkDds(dds_create_topic(pp, &skillsynth_proto_JointState_desc,
                                       SKILLSYNTH_TOPIC_STATE, nullptr, nullptr),
                      "dds_create_topic(" SKILLSYNTH_TOPIC_STATE ")");
  const dds_entity_t status_topic =
      proto::checkDds(dds_create_topic(pp, &skillsynth_proto_ControllerStatus_desc,
                                       SKILLSYNTH_TOPIC_STATUS, nullptr, nullptr),
                      "dds_create_topic(" SKILLSYNTH_TOPIC_STATUS ")");

  if (participant->secure() && options.setpoint_take == SetpointTake::kListener) {
    const dds_entity_t r = newSetpointReader(proto::kSetpointPartitionAny);
    if (r > 0) {
      setpoint_reader = Entity(r, "dds_create_reader(setpoint)");
      reader_partition = proto::kSetpointPartitionAny;
      narrowing = true;
      if (participant->files().setpoint_payload_protected) {
        std::fprintf(stderr,
                     "skillsynth-rt: warning: %s protects the setpoint payload on its own "
                     "(data_protection_kind): Cyclone DDS 0.10.2 may then drop a setpoint each "
                     "time the setpoint reader follows a new owner; make the governance again "
                     "with toolchain/security/make-pki, for every participant "
                     "(docs/security.md, Flood)\n",
                     participant->files().governance.c_str());
      }
    } else {
      std::fprintf(stderr,
                   "skillsynth-rt: warning: %s: the controller's grant names no setpoint "
                   "partition (%s, a folder made before them): setpoints are read in the "
                   "default partition, where a permitted host that does not own the stream "
                   "still reaches the controller (docs/security.md, Flood)\n",
                   participant->files().permissions.c_str(), dds_strretcode(r));
    }
  }
  if (setpoint_reader.get() == 0) {
    setpoint_reader = Entity(newSetpointReader(nullptr), "dds_create_reader(setpoint)");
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
  if (options.setpoint_take == SetpointTake::kThread) {
    setpoint_waitset = Entity(dds_create_waitset(pp), "dds_create_waitset(setpoint)");
    setpoint_guard = Entity(dds_create_guardcondition(pp), "dds_create_guardcondition(setpoint)");
    proto::checkDds(dds_waitset_attach(setpoint_waitset.get(), setpoint_cond, setpoint_cond),
                    "dds_waitset_attach(setpoint)");
    proto::checkDds(
        dds_waitset_attach(setpoint_waitset.get(), setpoint_guard.get(), setpoint_guard.get()),
        "dds_waitset_attach(setpoint guard)");
  } else if (options.setpoint_take == SetpointTake::kCommsThread) {
    proto::checkDds(dds_waitset_attach(waitset.get(), setpoint_cond, setpoint_cond),
                    "dds_waitset_attach");
  }
  proto::checkDds(dds_waitset_attach(waitset.get(), command_cond, command_cond),
                  "dds_waitset_attach");
  proto::checkDds(dds_waitset_attach(waitset.get(), guard.get(), guard.get()),
                  "dds_waitset_attach");
}

dds_entity_t DdsComms::Impl::newSetpointReader(const char* partition) noexcept {
  dds_qos_t* qos = skillsynth_create_qos(SKILLSYNTH_QOS_SETPOINT_READER);
  if (qos == nullptr) {
    return DDS_RETCODE_OUT_OF_RESOURCES;
  }
  if (partition != nullptr) {
    dds_qset_partition1(qos, partition);
  }
  dds_listener_t* listener = nullptr;
  if (options.setpoint_take == SetpointTake::kListener) {
    // Called on Cyclone's delivery thread for each sample that passed the
    // topic filter; takeSetpoints is bounded and allocation-free.
    listener = dds_create_listener(this);
    dds_lset_data_available(listener, [](dds_entity_t reader, void* arg) {
      static_cast<DdsComms::Impl*>(arg)->takeSetpoints(reader);
    });
  }
  const dds_entity_t reader = dds_create_reader(participant->get(), setpoint_topic, qos, listener);
  if (listener != nullptr) {
    dds_delete_listener(listener);  // the reader keeps its own copy
  }
  dds_delete_qos(qos);
  return reader;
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
    followLoop();
    followOwner(monotonicNs());
    if (options.setpoint_take == SetpointTake::kCommsThread) {
      takeSetpoints(setpoint_reader.get());
    }
    takeCommands();
    drainStates();
    maybePublishStatus(monotonicNs());
  }
}

void DdsComms::Impl::runSetpointThread() noexcept {
  // Above every SCHED_OTHER thread on its CPUs (the builds and jobs of a
  // shared box), so a setpoint is taken as soon as it arrives; the RT CPU is
  // not among them (the main thread's mask), so it never delays the loop.
  if (options.setpoint_priority > 0) {
    sched_param param{};
    param.sched_priority = options.setpoint_priority;
    (void)pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  }
  (void)pthread_setname_np(pthread_self(), "ss-dds-setpoint");
  while (!stop_requested.load(std::memory_order_acquire)) {
    std::array<dds_attach_t, 2> triggered{};
    (void)dds_waitset_wait(setpoint_waitset.get(), triggered.data(), triggered.size(),
                           DDS_INFINITY);
    takeSetpoints(setpoint_reader.get());
  }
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
  if (impl_->options.receive_priority > 0) {
    impl_->receive_threads =
        comms::raiseReceiveThreads(impl_->options.receive_priority, 1'000'000'000);
  }
  impl_->stop_requested.store(false, std::memory_order_release);
  impl_->thread = std::thread([impl = impl_.get()] { impl->run(); });
  if (impl_->options.setpoint_take == SetpointTake::kThread) {
    impl_->setpoint_thread = std::thread([impl = impl_.get()] { impl->runSetpointThread(); });
  }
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
  if (impl_->setpoint_thread.joinable()) {
    impl_->stop_requested.store(true, std::memory_order_release);
    (void)dds_set_guardcondition(impl_->setpoint_guard.get(), true);
    impl_->setpoint_thread.join();
  }
  // The readers first: their deletion waits for a listener call in progress.
  impl_->retiring_reader.reset();
  impl_->setpoint_reader.reset();
  impl_->setpoint_guard.reset();
  impl_->setpoint_waitset.reset();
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

bool DdsComms::secure() const noexcept {
  return impl_->participant && impl_->participant->secure();
}

int DdsComms::receiveThreadsRaised() const noexcept {
  return impl_->receive_threads.raised;
}

const std::string& DdsComms::receiveThreadsError() const noexcept {
  return impl_->receive_threads.error;
}

DdsCommsCounters DdsComms::counters() const noexcept {
  DdsCommsCounters c;
  const comms::SetpointCounters& sp = impl_->gate.setpoints();
  c.setpoints_received = sp.received.load(std::memory_order_relaxed);
  c.setpoints_accepted = sp.accepted.load(std::memory_order_relaxed);
  c.setpoints_rejected = sp.rejected.load(std::memory_order_relaxed);
  c.setpoints_superseded = impl_->setpoints_superseded.load(std::memory_order_relaxed);
  c.commands_received = impl_->commands_received.load(std::memory_order_relaxed);
  c.commands_rejected = impl_->commands_rejected.load(std::memory_order_relaxed);
  c.states_published = impl_->states_published.load(std::memory_order_relaxed);
  c.statuses_published = impl_->statuses_published.load(std::memory_order_relaxed);
  return c;
}

}  // namespace skillsynth::rt
