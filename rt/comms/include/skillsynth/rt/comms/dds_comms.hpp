#pragma once
// The DDS comms thread of skillsynth-rt: the non-RT party of a
// ControllerChannels that speaks Cyclone DDS (proto/). It waits on a waitset
// for commands (and for setpoints, unless a listener or a thread of their own
// takes them: SetpointTake), admits only the stream owner's setpoints, within
// a per-writer rate, validated (rt::validateSetpoint), into the setpoint
// mailbox (DDS topic filters reject the rest before they are stored), judges
// each command (robot id, lifespan) and forwards it to the command
// ring, drains the RT thread's state ring into JointState samples (every
// `state_decimation`-th cycle) and publishes ControllerStatus at
// `status_rate_hz` and on every change (state, fault, command acknowledgement,
// rejected setpoint). The RT thread never sees a DDS call or type.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "skillsynth/hal/robot_config.hpp"
#include "skillsynth/rt/comms_endpoint.hpp"
#include "skillsynth/rt/controller_channels.hpp"

namespace skillsynth::rt {

/// Which thread takes the setpoints from DDS (docs/latency.md measures each
/// against ddsperf).
enum class SetpointTake : std::uint8_t {
  /// The comms thread's waitset, with commands, state and status.
  kCommsThread = 0,
  /// A data-available listener: Cyclone's delivery thread (the receive thread
  /// on loopback) takes the sample as it arrives, no further thread wake-up.
  kListener = 1,
  /// A waitset on a thread of its own, SCHED_FIFO at `setpoint_priority`.
  kThread = 2,
};

struct DdsCommsOptions {
  std::uint32_t domain_id = 0;              ///< DDS domain (CYCLONEDDS_URI selects interfaces)
  unsigned state_decimation = 1;            ///< publish every N-th state sample (>= 1)
  double status_rate_hz = 10.0;             ///< periodic status rate (plus on every change)
  std::int64_t poll_period_ns = 1'000'000;  ///< longest wait between state-ring drains
  /// Per-writer rate limits, applied before a sample enters a reader's
  /// history (above them a writer's samples are rejected as rate_limited).
  double setpoint_rate_hz = 1000.0;   ///< sustained setpoints per second per writer
  std::uint32_t setpoint_burst = 32;  ///< setpoints a writer may send at once
  double command_rate_hz = 20.0;      ///< sustained commands per second per writer
  std::uint32_t command_burst = 10;   ///< commands a writer may send at once
  /// DDS Security: a participant folder of toolchain/security/make-pki, or
  /// empty for the plain participant. start() throws
  /// proto::SecurityConfigError when its files fail the check or the
  /// plugins refuse them.
  std::string security_dir;
  SetpointTake setpoint_take = SetpointTake::kListener;
  /// kThread: SCHED_FIFO priority of the setpoint thread (0: SCHED_OTHER).
  /// It runs off the RT CPU (it inherits the main thread's mask), so it never
  /// delays the loop; a refused priority leaves it SCHED_OTHER.
  int setpoint_priority = 0;
  /// SCHED_FIFO priority of Cyclone's receive threads (recv, recvUC): with the
  /// listener take they take the setpoints, and at SCHED_FIFO they run as soon
  /// as a setpoint arrives instead of when the CPU's other threads let them
  /// (docs/latency.md). 0: Cyclone's default (SCHED_OTHER). They run off the RT
  /// CPU (the main thread's mask); a refused priority leaves them SCHED_OTHER
  /// (receiveThreadsRaised says so).
  int receive_priority = 0;
};

/// Counters of the comms thread (also published in ControllerStatus). Any
/// thread may read them.
struct DdsCommsCounters {
  std::uint64_t setpoints_received = 0;
  std::uint64_t setpoints_accepted = 0;
  std::uint64_t setpoints_rejected = 0;
  /// Accepted but never taken by the loop: the mailbox keeps the newest, and
  /// a newer one came before the next cycle (a burst from a late host).
  std::uint64_t setpoints_superseded = 0;
  std::uint64_t commands_received = 0;
  std::uint64_t commands_rejected = 0;
  std::uint64_t states_published = 0;
  std::uint64_t statuses_published = 0;
};

class DdsComms final : public CommsEndpoint {
 public:
  /// Keeps references to `channels` (must outlive this object); copies what it
  /// needs of `config` (name = the robot id on the wire, actuator names and
  /// limits). Non-RT; throws std::invalid_argument for a bad config/options.
  DdsComms(ControllerChannels& channels, const hal::RobotConfig& config,
           const DdsCommsOptions& options);
  ~DdsComms() override;
  DdsComms(const DdsComms&) = delete;
  DdsComms& operator=(const DdsComms&) = delete;

  /// Creates the DDS participant, topics, readers and writers and starts the
  /// comms thread (SCHED_OTHER). Call it before the calling thread becomes
  /// real-time: Cyclone's own threads inherit its scheduling. Throws
  /// std::runtime_error naming the failed DDS call.
  void start() override;
  /// Stops and joins the thread, deletes the DDS entities. Idempotent.
  void stop() noexcept override;

  /// True once start() made a participant with the DDS Security plugins.
  [[nodiscard]] bool secure() const noexcept;

  /// Snapshot of the counters; any thread.
  [[nodiscard]] DdsCommsCounters counters() const noexcept;

  /// After start() with `receive_priority` > 0: how many of Cyclone's
  /// receive threads run at it, and why one was refused (empty: none was).
  [[nodiscard]] int receiveThreadsRaised() const noexcept;
  [[nodiscard]] const std::string& receiveThreadsError() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace skillsynth::rt
