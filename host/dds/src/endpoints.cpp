#include "skillsynth/host/dds/endpoints.hpp"

#include <array>
#include <thread>
#include <type_traits>

#include "skillsynth/hal/joint_types.hpp"
#include "skillsynth/proto/topics.h"

namespace skillsynth::host::dds {

static_assert(skillsynth_proto_MAX_JOINTS == hal::kMaxJoints,
              "proto/idl/Common.idl MAX_JOINTS must equal hal::kMaxJoints");

namespace {

template <typename T>
struct TopicTraits;

template <>
struct TopicTraits<Setpoint> {
  static dds_entity_t topic(const Domain& d) { return d.setpointTopic(); }
  static constexpr skillsynth_qos_kind kWriterQos = SKILLSYNTH_QOS_SETPOINT;
  static constexpr skillsynth_qos_kind kReaderQos = SKILLSYNTH_QOS_SETPOINT;
};
template <>
struct TopicTraits<State> {
  static dds_entity_t topic(const Domain& d) { return d.stateTopic(); }
  static constexpr skillsynth_qos_kind kWriterQos = SKILLSYNTH_QOS_STATE_WRITER;
  static constexpr skillsynth_qos_kind kReaderQos = SKILLSYNTH_QOS_STATE_READER;
};
template <>
struct TopicTraits<Status> {
  static dds_entity_t topic(const Domain& d) { return d.statusTopic(); }
  static constexpr skillsynth_qos_kind kWriterQos = SKILLSYNTH_QOS_STATUS;
  static constexpr skillsynth_qos_kind kReaderQos = SKILLSYNTH_QOS_STATUS;
};
template <>
struct TopicTraits<CommandMsg> {
  static dds_entity_t topic(const Domain& d) { return d.commandTopic(); }
  static constexpr skillsynth_qos_kind kWriterQos = SKILLSYNTH_QOS_COMMAND;
  static constexpr skillsynth_qos_kind kReaderQos = SKILLSYNTH_QOS_COMMAND;
};

template <>
struct TopicTraits<TeleopStatus> {
  static dds_entity_t topic(const Domain& d) { return d.teleopStatusTopic(); }
  static constexpr skillsynth_qos_kind kWriterQos = SKILLSYNTH_QOS_STATUS;
  static constexpr skillsynth_qos_kind kReaderQos = SKILLSYNTH_QOS_STATUS;
};

constexpr std::size_t kTakeBatch = 16;

}  // namespace

template <typename T>
Writer<T>::Writer(const Domain& domain) {
  const proto::Qos qos(skillsynth_create_qos(TopicTraits<T>::kWriterQos));
  if constexpr (std::is_same_v<T, Setpoint>) {
    // Secure: this host's own setpoint partition, the only one its grant
    // lets it publish setpoints in (proto/setpoint_partition.hpp). A folder
    // whose grant names no partition (made before them) is refused there:
    // it then publishes in the default partition, as before.
    if (!domain.setpointPartition().empty()) {
      dds_qset_partition1(qos.get(), domain.setpointPartition().c_str());
      const dds_entity_t w =
          dds_create_writer(domain.participant(), domain.setpointTopic(), qos.get(), nullptr);
      if (w > 0) {
        writer_ = proto::Entity(w, "dds_create_writer");
        return;
      }
      dds_qset_partition(qos.get(), 0, nullptr);
    }
  }
  writer_ = proto::Entity(
      dds_create_writer(domain.participant(), TopicTraits<T>::topic(domain), qos.get(), nullptr),
      "dds_create_writer");
}

template <typename T>
void Writer<T>::write(const T& sample) {
  proto::checkDds(dds_write(writer_.get(), &sample), "dds_write");
}

template <typename T>
std::uint32_t Writer<T>::matchedReaders() const {
  dds_publication_matched_status_t st{};
  proto::checkDds(dds_get_publication_matched_status(writer_.get(), &st),
                  "dds_get_publication_matched_status");
  return st.current_count;
}

template <typename T>
bool Writer<T>::waitForReaders(std::uint32_t count, std::chrono::milliseconds timeout) {
  // A waitset on the writer's publication-matched status: wakes on each match.
  proto::checkDds(dds_set_status_mask(writer_.get(), DDS_PUBLICATION_MATCHED_STATUS),
                  "dds_set_status_mask");
  const proto::Entity ws(dds_create_waitset(dds_get_participant(writer_.get())),
                         "dds_create_waitset");
  proto::checkDds(dds_waitset_attach(ws.get(), writer_.get(), 0), "dds_waitset_attach");
  const std::int64_t deadline_ns =
      monotonicNs() + std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
  for (;;) {
    if (matchedReaders() >= count) {
      return true;
    }
    const std::int64_t left_ns = deadline_ns - monotonicNs();
    if (left_ns <= 0) {
      return false;
    }
    std::array<dds_attach_t, 1> xs{};
    (void)dds_waitset_wait(ws.get(), xs.data(), xs.size(), left_ns);
    std::uint32_t status = 0;
    (void)dds_take_status(writer_.get(), &status, DDS_PUBLICATION_MATCHED_STATUS);
  }
}

template <typename T>
Reader<T>::Reader(const Domain& domain) {
  const proto::Qos qos(skillsynth_create_qos(TopicTraits<T>::kReaderQos));
  reader_ = proto::Entity(
      dds_create_reader(domain.participant(), TopicTraits<T>::topic(domain), qos.get(), nullptr),
      "dds_create_reader");
  waitset_ = proto::Entity(dds_create_waitset(domain.participant()), "dds_create_waitset");
  const dds_entity_t cond = proto::checkDds(dds_create_readcondition(reader_.get(), DDS_ANY_STATE),
                                            "dds_create_readcondition");
  proto::checkDds(dds_waitset_attach(waitset_.get(), cond, cond), "dds_waitset_attach");
}

template <typename T>
bool Reader<T>::wait(std::chrono::nanoseconds timeout) {
  std::array<dds_attach_t, 1> xs{};
  const dds_return_t n = dds_waitset_wait(waitset_.get(), xs.data(), xs.size(),
                                          static_cast<dds_duration_t>(timeout.count()));
  return n > 0;
}

template <typename T>
std::size_t Reader<T>::takeAll(std::vector<T>& out) {
  std::size_t taken = 0;
  std::array<T, kTakeBatch> buf{};
  for (;;) {
    std::array<void*, kTakeBatch> ptrs{};
    std::array<dds_sample_info_t, kTakeBatch> infos{};
    for (std::size_t i = 0; i < kTakeBatch; ++i) {
      ptrs[i] = &buf[i];
    }
    const dds_return_t n =
        dds_take(reader_.get(), ptrs.data(), infos.data(), kTakeBatch, kTakeBatch);
    if (n < 0) {
      proto::checkDds(n, "dds_take");
    }
    for (dds_return_t i = 0; i < n; ++i) {
      if (infos[i].valid_data) {
        out.push_back(buf[i]);
        ++taken;
      }
    }
    if (static_cast<std::size_t>(n) < kTakeBatch) {
      return taken;
    }
  }
}

template class Writer<Setpoint>;
template class Writer<CommandMsg>;
template class Writer<State>;
template class Writer<Status>;
template class Writer<TeleopStatus>;
template class Reader<Setpoint>;
template class Reader<CommandMsg>;
template class Reader<State>;
template class Reader<Status>;
template class Reader<TeleopStatus>;

}  // namespace skillsynth::host::dds
