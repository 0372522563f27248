#pragma once
// The built-in test reference of skillsynth-rt (--reference step|sine): a
// CommsEndpoint that plays a timestamped setpoint stream into
// ControllerChannels::setpoints at 30 Hz (as the host's playback would over
// DDS), sends `enable` once the supervisor reports DISABLED when
// ReferenceOptions::auto_enable says so, and drains the
// state ring. It stands in for the DDS comms thread until that is used.
//
// Two ways to drive it, never both:
//  - start()/stop(): its own non-RT thread on CLOCK_MONOTONIC (real-time runs);
//  - pollFromLoop(now_ns) from the loop's before_cycle hook (free-run runs, so
//    the stream follows simulated time; see beforeCycleHook()).

#include <atomic>
#include <cstdint>
#include <thread>

#include "skillsynth/hal/robot_config.hpp"
#include "skillsynth/rt/comms_endpoint.hpp"
#include "skillsynth/rt/controller_channels.hpp"
#include "skillsynth/rt/setpoint_validator.hpp"

namespace skillsynth::rt {

enum class ReferenceKind : std::uint8_t {
  kStep = 0,  ///< base, then base + step_rad on every actuator at step_at_s
  kSine = 1,  ///< base + amplitude sin(2 pi f t) on every actuator (velocity fed forward)
};

struct ReferenceOptions {
  ReferenceKind kind = ReferenceKind::kStep;
  double rate_hz = 30.0;           ///< setpoint rate (mocap rate of the source papers)
  double step_rad = 0.2;           ///< step size
  double step_at_s = 1.0;          ///< step time after the first setpoint
  double amplitude_rad = 0.2;      ///< sine amplitude
  double frequency_hz = 0.5;       ///< sine frequency
  double limit_margin_rad = 0.05;  ///< the reference keeps this far inside the position limits
  /// Send `enable` by itself once the supervisor is DISABLED, and before it
  /// `home` when a joint is not referenced (enable waits for the homing to
  /// end). Off by default: fine on the bench mock, on real hardware only when
  /// the operator asks.
  bool auto_enable = false;
};

/// The reference as a function of time: pure, noexcept, allocation-free.
class ReferenceGenerator {
 public:
  /// Non-RT. Throws std::invalid_argument when the reference cannot fit the
  /// position limits of an actuator (names it) or an option is out of range.
  ReferenceGenerator(const hal::RobotConfig& config, const ReferenceOptions& options);

  /// Fills position, velocity, zero feed-forward, mode and joint count for
  /// time `t_ns` since the stream began (stamp and sequence left alone).
  void fill(std::int64_t t_ns, Setpoint& out) const noexcept;

  /// Position of actuator `j` at `t_ns`, rad.
  [[nodiscard]] double positionRad(std::uint32_t j, std::int64_t t_ns) const noexcept;
  /// The base (pre-step, sine centre) of actuator `j`, rad.
  [[nodiscard]] double baseRad(std::uint32_t j) const noexcept { return base_rad_[j]; }
  [[nodiscard]] std::uint32_t jointCount() const noexcept { return joint_count_; }
  [[nodiscard]] const ReferenceOptions& options() const noexcept { return options_; }

 private:
  ReferenceOptions options_;
  std::uint32_t joint_count_ = 0;
  hal::JointVector base_rad_{};
};

class ReferenceSource final : public CommsEndpoint {
 public:
  /// Non-RT. `channels` must outlive the source. Throws as ReferenceGenerator.
  ReferenceSource(const hal::RobotConfig& config, const ReferenceOptions& options,
                  ControllerChannels& channels);
  ~ReferenceSource() override;
  ReferenceSource(const ReferenceSource&) = delete;
  ReferenceSource& operator=(const ReferenceSource&) = delete;

  /// Starts the 30 Hz thread. Non-RT.
  void start() override;
  /// Stops and joins it. Idempotent.
  void stop() noexcept override;

  /// One step of the source at `now_ns` on the calling thread, which must then
  /// be the only party on the comms side of the channels (the free-running
  /// loop's own thread). RT-safe: noexcept, no allocation, no lock.
  void pollFromLoop(std::int64_t now_ns) noexcept;

  /// LoopHooks::before_cycle adapter: context is a ReferenceSource*.
  static void beforeCycleHook(void* context, std::uint64_t cycle, std::int64_t now_ns) noexcept;

  [[nodiscard]] std::uint64_t setpointsSent() const noexcept { return sent_.load(); }
  [[nodiscard]] std::uint64_t setpointsRejected() const noexcept { return rejected_.load(); }
  [[nodiscard]] std::uint64_t statesDrained() const noexcept { return drained_.load(); }
  [[nodiscard]] bool enableSent() const noexcept { return enable_sent_.load(); }
  [[nodiscard]] bool homeSent() const noexcept { return home_sent_.load(); }
  [[nodiscard]] const ReferenceGenerator& generator() const noexcept { return generator_; }

 private:
  void threadMain() noexcept;

  ReferenceGenerator generator_;
  SetpointLimits limits_;
  ControllerChannels& channels_;
  std::int64_t interval_ns_;

  // State of whichever thread drives the source.
  Setpoint setpoint_{};
  StatusSnapshot status_{};
  StateSample drained_sample_{};
  bool started_stream_ = false;
  std::int64_t stream_start_ns_ = 0;
  std::int64_t next_send_ns_ = 0;
  std::uint64_t sequence_ = 0;

  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> sent_{0};
  std::atomic<std::uint64_t> rejected_{0};
  std::atomic<std::uint64_t> drained_{0};
  std::atomic<bool> enable_sent_{false};
  std::atomic<bool> home_sent_{false};
};

}  // namespace skillsynth::rt
