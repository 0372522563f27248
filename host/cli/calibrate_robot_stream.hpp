#pragma once
// `calibrate --capture`'s robot side: a 50 Hz setpoint stream that moves the
// robot to each posture (a smoothstep at most --speed rad/s) and keeps the
// controller's 0.2 s setpoint watchdog fed while the operator holds still,
// and the controller's status watched (calibrate_capture.cpp).

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "calibrate_capture.hpp"
#include "skillsynth/host/dds/controller_client.hpp"
#include "skillsynth/host/dds/stream_watch.hpp"

namespace skillsynth::cli {

class CaptureRobotStream {
 public:
  /// The session cannot start (no controller, FAULT or ESTOP, other joints,
  /// an enable refused) or the controller left the stream.
  struct Failure : std::runtime_error {
    using std::runtime_error::runtime_error;
  };

  /// Waits for the controller's status and state (--wait), checks its joints
  /// are `names`, sends enable with --enable. Throws Failure.
  CaptureRobotStream(const CaptureOptions& o, const std::vector<std::string>& names);

  /// From where it is commanded now to `q` in a smooth move at most
  /// --speed rad/s on any joint.
  void moveTo(const std::vector<double>& q);
  [[nodiscard]] std::int64_t moveEndNs() const { return move_start_ns_ + move_ns_; }

  /// Sends the setpoint when one is due and reads the controller's status;
  /// throws Failure when the controller left the stream (FAULT, ESTOP, HOLD,
  /// a rejected setpoint).
  void tick(std::int64_t now);

  /// The end of the session: hold now, not after the watchdog.
  void finish();

 private:
  void send(std::uint8_t mode, std::int64_t now);

  const CaptureOptions& o_;
  host::dds::Domain domain_;
  host::dds::Writer<host::dds::Setpoint> writer_;
  host::dds::Reader<host::dds::Status> status_reader_;
  host::dds::Reader<host::dds::State> state_reader_;
  std::optional<host::dds::StreamWatch> watch_;
  std::vector<host::dds::Status> statuses_;
  host::dds::Setpoint msg_{};
  std::uint64_t sequence_ = 0;
  std::int64_t stamp_ns_ = 0;
  std::int64_t last_sent_ns_ = 0;
  std::vector<double> commanded_, from_, to_;
  std::int64_t move_start_ns_ = 0;
  std::int64_t move_ns_ = 0;
};

}  // namespace skillsynth::cli
