#pragma once
// Typed readers and writers of the skillsynth topics for host tools and tests.
// Each owns its DDS entity; the Domain must outlive it. Non-RT.

#include <chrono>
#include <cstdint>
#include <vector>

#include "skillsynth/host/dds/domain.hpp"
#include "skillsynth/proto/ControllerCommand.h"
#include "skillsynth/proto/ControllerStatus.h"
#include "skillsynth/proto/JointSetpoint.h"
#include "skillsynth/proto/JointState.h"
#include "skillsynth/proto/TeleopStatus.h"

namespace skillsynth::host::dds {

using Setpoint = skillsynth_proto_JointSetpoint;
using State = skillsynth_proto_JointState;
using Status = skillsynth_proto_ControllerStatus;
using CommandMsg = skillsynth_proto_ControllerCommand;
using TeleopStatus = skillsynth_proto_TeleopStatus;

/// A writer of `T` on its topic with the shared QoS.
template <typename T>
class Writer {
 public:
  explicit Writer(const Domain& domain);
  /// Publishes one sample. Throws on a DDS error.
  void write(const T& sample);
  /// Waits until at least `count` readers match; false on timeout.
  [[nodiscard]] bool waitForReaders(std::uint32_t count, std::chrono::milliseconds timeout);
  /// Matched readers now.
  [[nodiscard]] std::uint32_t matchedReaders() const;
  [[nodiscard]] dds_entity_t handle() const noexcept { return writer_.get(); }

 private:
  proto::Entity writer_;
};

/// A reader of `T`. For JointState the history keeps the last
/// SKILLSYNTH_STATE_READER_DEPTH samples, for the others the topic's QoS.
template <typename T>
class Reader {
 public:
  explicit Reader(const Domain& domain);
  /// Blocks until data is available or `timeout` passes; true when data is there.
  [[nodiscard]] bool wait(std::chrono::nanoseconds timeout);
  /// Takes every available valid sample (appends to `out`); returns how many.
  std::size_t takeAll(std::vector<T>& out);
  [[nodiscard]] dds_entity_t handle() const noexcept { return reader_.get(); }

 private:
  proto::Entity reader_;
  proto::Entity waitset_;
};

extern template class Writer<Setpoint>;
extern template class Writer<CommandMsg>;
extern template class Writer<State>;
extern template class Writer<Status>;
extern template class Writer<TeleopStatus>;
extern template class Reader<Setpoint>;
extern template class Reader<CommandMsg>;
extern template class Reader<State>;
extern template class Reader<Status>;
extern template class Reader<TeleopStatus>;

}  // namespace skillsynth::host::dds
