#pragma once
// The cyclic executive: runs one Controller against one HardwareInterface on
// absolute deadlines and moves data through the ControllerChannels. It owns
// every buffer the loop touches (frames, samples, latency histograms, tracking
// statistics), so nothing is allocated once it is constructed.
//
// Each cycle, on the RT thread:
//   wait for the deadline (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME);
//   a failure other than EINTR is counted and faults the controller)
//   pop at most kMaxCommandsPerCycle commands -> Controller::applyCommand
//   newest setpoint (triple buffer) -> Controller::offerSetpoint
//   hal.readFromRt -> Controller::cycle -> hal.writeFromRt
//   push the StateSample (a full ring drops it, counted)
//   record wake-up latency (wake - deadline) and compute time (end - wake)
//   every N cycles: write the StatusSnapshot with the latency summary
//   next deadline += period; if it has already passed, the cycle overran:
//   counted, the missed periods skipped, and the next cycle tells the
//   controller how late it is (consecutive overruns, or one stall longer than
//   safety.stall_fault_s, become a FAULT there).
// After the last cycle, still on the RT thread, one more write puts every
// actuator at the backend's safe output (the final safe cycle), so whatever
// ends the loop, the last thing the hardware received is safe.
//
// Free-running mode (tests, benchmarks, --free-run): no sleep; the control
// time is simulated, now = t0 + k * period (k counts skipped periods too).
// Compute time is still measured on CLOCK_MONOTONIC, and a cycle whose work
// takes longer than a period counts as an overrun as it would on the clock.
// No wake-up latency is recorded in this mode.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

#include "skillsynth/hal/cyclic_io.hpp"
#include "skillsynth/rt/controller.hpp"
#include "skillsynth/rt/controller_channels.hpp"
#include "skillsynth/rt/latency_histogram.hpp"
#include "skillsynth/rt/rt_setup.hpp"
#include "skillsynth/rt/tracking_error.hpp"

namespace skillsynth::rt {

enum class ClockMode : std::uint8_t {
  kRealTime = 0,  ///< sleep to absolute CLOCK_MONOTONIC deadlines
  kFreeRun = 1,   ///< no sleep; simulated time advances one period per cycle
};

/// The time the controller is given in real-time mode (its `now_ns`: the
/// clock of velocity estimation, setpoint age and the state stamps).
enum class ControlTime : std::uint8_t {
  /// CLOCK_MONOTONIC at wake-up: the inputs are sampled right after, so a
  /// plant that moves in real time (real hardware) is differentiated over the
  /// real interval.
  kWake = 0,
  /// The cycle's deadline (period grid, skipped periods included): for a
  /// plant whose own time advances exactly one period per cycle (the bench
  /// mock), so wake-up jitter cannot fake velocity spikes.
  kDeadline = 1,
};

/// Optional calls into the owner, made on the RT thread. Plain function
/// pointers (no std::function: nothing to allocate); each must be noexcept,
/// non-blocking and allocation-free like the cycle itself.
struct LoopHooks {
  void* context = nullptr;
  /// Before each cycle's work, with the cycle index and the control time.
  void (*before_cycle)(void* context, std::uint64_t cycle, std::int64_t now_ns) noexcept = nullptr;
  /// Once, on the RT thread, right before the first cycle (after set-up).
  void (*loop_begin)(void* context) noexcept = nullptr;
  /// Once, on the RT thread, after the last cycle.
  void (*loop_end)(void* context) noexcept = nullptr;
};

struct ExecutiveOptions {
  ClockMode mode = ClockMode::kRealTime;
  std::int64_t period_ns = 2'000'000;             ///< loop period (config period_ns)
  ControlTime control_time = ControlTime::kWake;  ///< real-time mode only (free run: simulated)
  std::uint64_t max_cycles = 0;            ///< stop after this many cycles; 0 = until requestStop()
  std::uint32_t status_every_cycles = 10;  ///< StatusSnapshot decimation (>= 1)
  /// Free-run only: simulated time of cycle 0, ns; negative = CLOCK_MONOTONIC at loop start.
  std::int64_t free_run_start_ns = -1;
  /// Free-run only: a cycle whose compute time exceeds a period overruns (the
  /// default, so a bench run shows what the clock would). false: simulated
  /// time alone counts, so a physics experiment gives the same result however
  /// loaded the host is (the physics bench, host/physics/bench_run.hpp).
  bool free_run_overruns = true;
  RtSetupOptions rt;            ///< the RT thread's steps (stack prefault, priority, CPU)
  bool rt_thread_setup = true;  ///< false: run the thread with default scheduling, no prefault
};

/// Counters of one run. Read after join() (or from the RT thread).
struct ExecutiveStats {
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;         ///< cycles that found their deadline already past
  std::uint64_t skipped_periods = 0;  ///< periods skipped after overruns
  std::uint64_t state_samples_dropped = 0;
  std::uint64_t hal_read_errors = 0;
  std::uint64_t hal_write_errors = 0;
  std::uint64_t commands_applied = 0;
  std::uint64_t sleep_errors = 0;  ///< clock_nanosleep failures other than EINTR
  bool final_safe_cycle = false;   ///< the safe outputs were written after the last cycle
  std::uint64_t max_stall_ns = 0;  ///< the latest start of any cycle after its slot
  std::uint64_t setpoints_offered = 0;
  /// Minor page faults of the RT thread between loop start and end
  /// (getrusage(RUSAGE_THREAD)); -1 when not measured (runOnCallingThread).
  std::int64_t rt_thread_minor_faults = -1;
  std::int64_t rt_thread_major_faults = -1;
  std::int64_t first_cycle_ns = 0;  ///< control time of cycle 0
  std::int64_t last_cycle_ns = 0;   ///< control time of the last cycle
};

/// Commands applied per cycle at most; the rest wait in the ring for the
/// next cycle, so a flood of commands cannot lengthen a cycle.
inline constexpr std::uint32_t kMaxCommandsPerCycle = 4;

/// Sleeps to the absolute CLOCK_MONOTONIC time `deadline_ns`, resuming after
/// signals. Returns 0, or the error clock_nanosleep reported (EINVAL for a
/// deadline it cannot represent). RT-safe.
[[nodiscard]] int sleepUntilNs(std::int64_t deadline_ns) noexcept;

class CyclicExecutive {
 public:
  /// Non-RT. References must outlive the executive. Gives the controller the
  /// backend's safe outputs. Throws std::invalid_argument on a non-positive
  /// period.
  CyclicExecutive(Controller& controller, hal::CyclicIo& hal, ControllerChannels& channels,
                  const ExecutiveOptions& options);
  ~CyclicExecutive();
  CyclicExecutive(const CyclicExecutive&) = delete;
  CyclicExecutive& operator=(const CyclicExecutive&) = delete;

  /// Non-RT, before start(). Replaces the hooks.
  void setHooks(const LoopHooks& hooks) noexcept { hooks_ = hooks; }

  /// Creates the RT thread, which prefaults its stack and sets its priority
  /// and affinity, then reports. If a step was refused and `allow_refused` is
  /// false the thread exits without running a cycle; otherwise the loop starts.
  /// Returns the thread's set-up report. Non-RT; call once.
  RtSetupReport start(bool allow_refused);

  /// Any thread. Asks the loop to end after the current cycle.
  void requestStop() noexcept { stop_requested_.store(true, std::memory_order_relaxed); }

  /// Non-RT. Waits until the loop has ended (max_cycles reached or stopped) or
  /// `timeout` passed; true when it has ended.
  bool waitForEnd(std::chrono::nanoseconds timeout);

  /// Non-RT. requestStop() and join the RT thread. Idempotent.
  void stop() noexcept;

  /// True between a successful start() and the end of the loop.
  [[nodiscard]] bool running() const noexcept { return running_.load(std::memory_order_acquire); }

  /// Free-run mode only, never while started: runs `cycles` cycles on the
  /// calling thread (hooks included), continuing the simulated time of any
  /// earlier call. For tests and benchmarks that step the loop themselves.
  void runOnCallingThread(std::uint64_t cycles) noexcept;

  /// Free-run, on the calling thread, after runOnCallingThread: the final
  /// safe cycle the RT thread runs after its last cycle. Idempotent.
  void finishOnCallingThread() noexcept;

  // Results: read after the loop has ended, or between runOnCallingThread calls.
  [[nodiscard]] const ExecutiveStats& stats() const noexcept { return stats_; }
  [[nodiscard]] const LatencyHistogram& wakeupLatency() const noexcept { return wakeup_; }
  [[nodiscard]] const LatencyHistogram& computeTime() const noexcept { return compute_; }
  [[nodiscard]] const TrackingError& trackingError() const noexcept { return tracking_; }
  /// The last cycle's state sample and outputs.
  [[nodiscard]] const StateSample& lastState() const noexcept { return state_; }
  [[nodiscard]] const hal::OutputFrame& lastOutputs() const noexcept { return outputs_; }
  [[nodiscard]] const ExecutiveOptions& options() const noexcept { return options_; }

 private:
  void threadMain() noexcept;
  void beginLoop() noexcept;
  void runCycle() noexcept;
  void writeFinalSafeCycle() noexcept;

  Controller& controller_;
  hal::CyclicIo& hal_;
  ControllerChannels& channels_;
  ExecutiveOptions options_;
  LoopHooks hooks_{};

  // Loop state: touched only by the thread running the loop.
  hal::SensorFrame sensors_{};
  hal::OutputFrame outputs_{};
  StateSample state_{};
  Setpoint setpoint_{};
  Command command_{};
  StatusSnapshot status_{};
  LatencyHistogram wakeup_{};
  LatencyHistogram compute_{};
  TrackingError tracking_{};
  ExecutiveStats stats_{};
  std::int64_t next_deadline_ns_ = 0;  // CLOCK_MONOTONIC (real time) or simulated (free run)
  bool loop_begun_ = false;
  bool pending_overrun_ = false;
  std::int64_t pending_late_ns_ = 0;  // skipped periods of the last overrun, ns
  bool pending_write_error_ = false;

  // Start-up handshake and end of loop (start-up / shutdown only, never per cycle).
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool setup_done_ = false;
  bool decided_ = false;
  bool go_ = false;
  bool ended_ = false;
  RtSetupReport thread_report_;
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> running_{false};
};

}  // namespace skillsynth::rt
