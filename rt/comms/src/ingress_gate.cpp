#include "ingress_gate.hpp"

#include <utility>

#include "wire.hpp"

namespace skillsynth::rt::comms {

namespace {

/// The last setpoint one delivering thread filtered, for which gate, and
/// the verdict its copy for a second reader gets.
struct FilteredSample {
  const IngressGate* gate = nullptr;
  std::uint64_t writer = 0;
  std::uint64_t sequence = 0;
  bool admitted = false;
};

// Constant-initialised: no allocation nor dynamic initialisation on first
// use in a Cyclone thread.
thread_local FilteredSample last_filtered{};

}  // namespace

std::string_view rejectionText(std::uint16_t last) noexcept {
  switch (static_cast<StreamRejection>(last >> 8)) {
    case StreamRejection::kNone:
      return {};
    case StreamRejection::kVerdict:
      return toString(static_cast<SetpointVerdict>(last & 0xff));
    case StreamRejection::kNotOwner:
      return "not_owner";
    case StreamRejection::kRateLimited:
      return "rate_limited";
  }
  return "unknown";
}

IngressGate::IngressGate(std::string robot, const SetpointLimits& limits, const IngressRates& rates)
    : robot_(std::move(robot)), limits_(limits), rates_(rates) {}

bool IngressGate::addresses(const char* wire_id) const noexcept {
  return wire::addressesRobot(wire_id, robot_);
}

void IngressGate::reject(WriterSlot* slot, StreamRejection why, SetpointVerdict verdict) noexcept {
  WriterCount what = WriterCount::kInvalid;
  switch (why) {
    case StreamRejection::kNotOwner:
      counters_.not_owner.fetch_add(1, std::memory_order_relaxed);
      what = WriterCount::kNotOwner;
      break;
    case StreamRejection::kRateLimited:
      counters_.rate_limited.fetch_add(1, std::memory_order_relaxed);
      what = WriterCount::kRateLimited;
      break;
    case StreamRejection::kVerdict:
    case StreamRejection::kNone:
      switch (verdict) {
        case SetpointVerdict::kNotFinite:
          counters_.non_finite.fetch_add(1, std::memory_order_relaxed);
          break;
        case SetpointVerdict::kJointCount:
          counters_.joint_count.fetch_add(1, std::memory_order_relaxed);
          break;
        case SetpointVerdict::kPositionLimit:
        case SetpointVerdict::kVelocityLimit:
          counters_.limit.fetch_add(1, std::memory_order_relaxed);
          break;
        case SetpointVerdict::kStaleSequence:
          counters_.sequence.fetch_add(1, std::memory_order_relaxed);
          what = WriterCount::kSequence;
          break;
        default:
          counters_.other.fetch_add(1, std::memory_order_relaxed);
          break;
      }
      why = StreamRejection::kVerdict;
      break;
  }
  writers_.count(slot, what);
  counters_.rejected.fetch_add(1, std::memory_order_relaxed);
  counters_.last.store(static_cast<std::uint16_t>((static_cast<unsigned>(why) << 8) |
                                                  static_cast<unsigned>(verdict)),
                       std::memory_order_relaxed);
}

bool IngressGate::admitSetpoint(const skillsynth_proto_JointSetpoint& sample, std::uint64_t writer,
                                std::int64_t now_ns) noexcept {
  if (!addresses(sample.robot_id)) {
    return false;  // another controller's stream: not ours to count
  }
  // Cyclone runs the filter once per matching reader, one after the other
  // on the delivering thread: with two readers, the second copy follows the
  // first on that thread. So the record of the last sample is the thread's
  // own: samples of other writers delivered meanwhile on other threads (recv,
  // recvUC, a flood) can neither tear it (a writer from one sample, the
  // sequence from another) nor come between a sample and its copy, as they
  // could with one record shared by all delivering threads.
  FilteredSample& last = last_filtered;
  const bool copy =
      last.gate == this && last.writer == writer && last.sequence == sample.sequence_number;
  if (copy && duplicate_readers_.load(std::memory_order_relaxed)) {
    // Both readers store what passed: the new one must be seen delivering
    // the owner's stream before the old one goes (DdsComms' hand-over).
    return last.admitted;
  }
  last = FilteredSample{this, writer, sample.sequence_number, false};
  counters_.received.fetch_add(1, std::memory_order_relaxed);
  WriterSlot* slot = writers_.slotFor(writer, WriterTopic::kSetpoint);
  const std::uint64_t owner = owner_.load(std::memory_order_acquire);
  if (owner != 0 && owner != writer) {
    reject(slot, StreamRejection::kNotOwner, SetpointVerdict::kOk);
    return false;
  }
  if (!writers_.limiterOf(slot).tryAdmit(now_ns, rates_.setpoint)) {
    reject(slot, StreamRejection::kRateLimited, SetpointVerdict::kOk);
    return false;
  }
  // Every check that needs no history (sequence 0 is stale to any stream):
  // an invalid flood never reaches the history either.
  Setpoint setpoint;
  wire::fromWire(sample, setpoint);
  const SetpointVerdict verdict = validateSetpoint(setpoint, limits_, 0);
  if (verdict != SetpointVerdict::kOk) {
    reject(slot, StreamRejection::kVerdict, verdict);
    return false;
  }
  last.admitted = true;
  return true;
}

bool IngressGate::admitCommand(const skillsynth_proto_ControllerCommand& sample,
                               std::uint64_t writer, std::int64_t now_ns) noexcept {
  if (!addresses(sample.robot_id)) {
    return false;
  }
  WriterSlot* slot = writers_.slotFor(writer, WriterTopic::kCommand);
  if (!writers_.limiterOf(slot).tryAdmit(now_ns, rates_.command)) {
    commands_rate_limited_.fetch_add(1, std::memory_order_relaxed);
    writers_.count(slot, WriterCount::kRateLimited);
    return false;
  }
  return true;
}

bool IngressGate::judgedBefore(std::uint64_t writer, std::uint64_t sequence) noexcept {
  for (const JudgedSample& j : judged_) {
    if (j.writer == writer && j.sequence == sequence) {
      return true;
    }
  }
  judged_[judged_next_] = JudgedSample{writer, sequence};
  judged_next_ = (judged_next_ + 1) % kJudgedHistory;
  return false;
}

bool IngressGate::takeSetpoint(const Setpoint& setpoint, std::uint64_t writer) noexcept {
  // Not cleared by openStream: the copy of a sample accepted before an
  // enable must not open the new stream again.
  if (judgedBefore(writer, setpoint.sequence) &&
      duplicate_readers_.load(std::memory_order_relaxed)) {
    return false;  // the other reader's copy of a sample judged already
  }
  WriterSlot* slot = writers_.slotFor(writer, WriterTopic::kSetpoint);
  // owner_ first: an owner of 0 stored by openStream makes its reopened_ visible.
  const std::uint64_t owner = owner_.load(std::memory_order_acquire);
  if (reopened_.exchange(false, std::memory_order_acq_rel)) {
    last_sequence_ = 0;
  }
  if (owner != 0 && owner != writer) {
    reject(slot, StreamRejection::kNotOwner, SetpointVerdict::kOk);
    return false;
  }
  const SetpointVerdict verdict = validateSetpoint(setpoint, limits_, last_sequence_);
  if (verdict != SetpointVerdict::kOk) {
    reject(slot, StreamRejection::kVerdict, verdict);
    return false;
  }
  if (owner == 0) {
    owner_.store(writer, std::memory_order_release);
    owner_changes_.fetch_add(1, std::memory_order_relaxed);
  }
  last_sequence_ = setpoint.sequence;
  writers_.count(slot, WriterCount::kAccepted);
  counters_.accepted.fetch_add(1, std::memory_order_relaxed);
  return true;
}

void IngressGate::openStream() noexcept {
  reopened_.store(true, std::memory_order_release);
  owner_.store(0, std::memory_order_release);
}

}  // namespace skillsynth::rt::comms
