#include "skillsynth/rt/cyclic_executive.hpp"

#include <pthread.h>
#include <sys/resource.h>
#include <time.h>

#include <cerrno>
#include <stdexcept>

#include "skillsynth/base/monotonic_clock.hpp"

namespace skillsynth::rt {
namespace {

using base::kNsPerS;
using base::monotonicNs;

struct ThreadFaults {
  std::int64_t minor = 0;
  std::int64_t major = 0;
};

ThreadFaults threadFaults() noexcept {
  rusage usage{};
  ::getrusage(RUSAGE_THREAD, &usage);
  return ThreadFaults{usage.ru_minflt, usage.ru_majflt};
}

}  // namespace

int sleepUntilNs(std::int64_t deadline_ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(deadline_ns % kNsPerS);
  // clock_nanosleep returns the error instead of setting errno; a signal
  // (EINTR) only interrupts the wait, the absolute deadline stays. Anything
  // else means it did not sleep at all: the caller must know.
  int err = 0;
  do {
    err = ::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
  } while (err == EINTR);
  return err;
}

CyclicExecutive::CyclicExecutive(Controller& controller, hal::CyclicIo& hal,
                                 ControllerChannels& channels, const ExecutiveOptions& options)
    : controller_(controller), hal_(hal), channels_(channels), options_(options) {
  controller_.setSafeOutputs(hal_);
  controller_.setReferencedAtStart(hal_);
  if (options_.period_ns <= 0) {
    throw std::invalid_argument("cyclic executive: period_ns must be positive, got " +
                                std::to_string(options_.period_ns));
  }
  if (options_.status_every_cycles == 0) {
    options_.status_every_cycles = 1;
  }
}

CyclicExecutive::~CyclicExecutive() {
  stop();
}

RtSetupReport CyclicExecutive::start(bool allow_refused) {
  if (thread_.joinable() || loop_begun_) {
    throw std::logic_error("cyclic executive: start() called twice");
  }
  thread_ = std::thread([this] { threadMain(); });
  RtSetupReport report;
  bool go = false;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [this] { return setup_done_; });
    report = thread_report_;
    go = report.allOk() || allow_refused;
    go_ = go;
    decided_ = true;
    running_.store(go, std::memory_order_release);
  }
  cv_.notify_all();
  if (!go) {
    thread_.join();
  }
  return report;
}

bool CyclicExecutive::waitForEnd(std::chrono::nanoseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return cv_.wait_for(lock, timeout, [this] { return ended_ || !go_; });
}

void CyclicExecutive::stop() noexcept {
  requestStop();
  if (thread_.joinable()) {
    thread_.join();
  }
  running_.store(false, std::memory_order_release);
}

void CyclicExecutive::threadMain() noexcept {
  (void)::pthread_setname_np(::pthread_self(), "ss-rt-loop");  // what ps -L and top show
  RtSetupReport report;
  try {
    if (options_.rt_thread_setup) {
      report = setUpRtThread(options_.rt);
    }
  } catch (...) {
    // Only std::bad_alloc can come out of the set-up (its messages); report
    // it as a refused first step rather than terminate.
    report.steps.push_back(
        RtStepResult{RtStep::kStackPrefault, false, false, ENOMEM, "set-up failed"});
  }
  {
    std::unique_lock<std::mutex> lock(mutex_);
    thread_report_ = std::move(report);
    setup_done_ = true;
    cv_.notify_all();
    cv_.wait(lock, [this] { return decided_; });
    if (!go_) {
      return;
    }
  }

  beginLoop();
  const ThreadFaults before = threadFaults();
  if (hooks_.loop_begin != nullptr) {
    hooks_.loop_begin(hooks_.context);
  }
  while (!stop_requested_.load(std::memory_order_relaxed) &&
         (options_.max_cycles == 0 || stats_.cycles < options_.max_cycles)) {
    runCycle();
  }
  writeFinalSafeCycle();
  if (hooks_.loop_end != nullptr) {
    hooks_.loop_end(hooks_.context);
  }
  const ThreadFaults after = threadFaults();
  stats_.rt_thread_minor_faults = after.minor - before.minor;
  stats_.rt_thread_major_faults = after.major - before.major;

  {
    std::lock_guard<std::mutex> lock(mutex_);
    ended_ = true;
    running_.store(false, std::memory_order_release);
  }
  cv_.notify_all();
}

void CyclicExecutive::runOnCallingThread(std::uint64_t cycles) noexcept {
  if (options_.mode != ClockMode::kFreeRun || thread_.joinable()) {
    return;
  }
  if (!loop_begun_) {
    beginLoop();
  }
  for (std::uint64_t i = 0; i < cycles; ++i) {
    runCycle();
  }
}

void CyclicExecutive::finishOnCallingThread() noexcept {
  if (options_.mode != ClockMode::kFreeRun || thread_.joinable() || !loop_begun_) {
    return;
  }
  writeFinalSafeCycle();
}

void CyclicExecutive::writeFinalSafeCycle() noexcept {
  if (stats_.final_safe_cycle) {
    return;
  }
  controller_.safeOutputs(outputs_);
  if (hal_.writeFromRt(outputs_) != hal::HalStatus::kOk) {
    ++stats_.hal_write_errors;
  }
  stats_.final_safe_cycle = true;
}

void CyclicExecutive::beginLoop() noexcept {
  loop_begun_ = true;
  if (options_.mode == ClockMode::kFreeRun) {
    next_deadline_ns_ =
        options_.free_run_start_ns >= 0 ? options_.free_run_start_ns : monotonicNs();
  } else {
    next_deadline_ns_ = monotonicNs() + options_.period_ns;
  }
  stats_.first_cycle_ns = next_deadline_ns_;
}

void CyclicExecutive::runCycle() noexcept {
  const bool real_time = options_.mode == ClockMode::kRealTime;
  const std::uint64_t cycle = stats_.cycles;
  const std::int64_t deadline_ns = next_deadline_ns_;
  std::int64_t wake_ns = 0;
  std::int64_t now_ns = 0;
  CycleTiming timing{pending_overrun_, pending_late_ns_, false};
  if (real_time) {
    if (sleepUntilNs(deadline_ns) != 0) {
      ++stats_.sleep_errors;
      timing.clock_error = true;
    }
    wake_ns = monotonicNs();
    now_ns = options_.control_time == ControlTime::kDeadline ? deadline_ns : wake_ns;
    wakeup_.record(wake_ns - deadline_ns, cycle);
    timing.late_ns += wake_ns - deadline_ns;
  } else {
    wake_ns = monotonicNs();
    now_ns = deadline_ns;
  }

  if (hooks_.before_cycle != nullptr) {
    hooks_.before_cycle(hooks_.context, cycle, now_ns);
  }
  for (std::uint32_t k = 0; k < kMaxCommandsPerCycle && channels_.commands.tryPop(command_); ++k) {
    controller_.applyCommand(command_);
    ++stats_.commands_applied;
  }
  if (channels_.setpoints.read(setpoint_)) {
    controller_.offerSetpoint(setpoint_, now_ns);
    ++stats_.setpoints_offered;
  }

  const hal::HalStatus read_status = hal_.readFromRt(sensors_);
  if (read_status != hal::HalStatus::kOk) {
    ++stats_.hal_read_errors;
  }
  // A failed write of the previous cycle is an I/O error the controller must
  // see as well: the outputs it computed did not reach the hardware.
  const hal::HalStatus input_status = read_status == hal::HalStatus::kOk && pending_write_error_
                                          ? hal::HalStatus::kDeviceError
                                          : read_status;
  if (timing.late_ns > 0 && static_cast<std::uint64_t>(timing.late_ns) > stats_.max_stall_ns) {
    stats_.max_stall_ns = static_cast<std::uint64_t>(timing.late_ns);
  }
  controller_.cycle(sensors_, input_status, timing, now_ns, outputs_, state_);
  const hal::HalStatus write_status = hal_.writeFromRt(outputs_);
  pending_write_error_ = write_status != hal::HalStatus::kOk;
  if (pending_write_error_) {
    ++stats_.hal_write_errors;
  }

  if (!channels_.states.tryPush(state_)) {
    ++stats_.state_samples_dropped;
  }
  tracking_.record(state_);

  const std::int64_t end_ns = monotonicNs();
  const std::int64_t compute_ns = end_ns - wake_ns;
  compute_.record(compute_ns, cycle);
  ++stats_.cycles;
  stats_.last_cycle_ns = now_ns;

  if (cycle % options_.status_every_cycles == 0) {
    status_ = controller_.status();
    status_.overruns = stats_.overruns;
    status_.state_samples_dropped = stats_.state_samples_dropped;
    status_.wakeup = wakeup_.summary();
    status_.compute = compute_.summary();
    channels_.status.write(status_);
  }

  // Next deadline. In free run the cycle "ends" at deadline + its real
  // compute time, so a cycle longer than a period overruns as on the clock.
  std::int64_t next_ns = deadline_ns + options_.period_ns;
  const std::int64_t done_ns = real_time ? monotonicNs() : deadline_ns + compute_ns;
  pending_overrun_ = done_ns > next_ns && (real_time || options_.free_run_overruns);
  pending_late_ns_ = 0;
  if (pending_overrun_) {
    const std::int64_t missed = (done_ns - next_ns) / options_.period_ns + 1;
    ++stats_.overruns;
    stats_.skipped_periods += static_cast<std::uint64_t>(missed);
    next_ns += missed * options_.period_ns;
    // The next cycle starts `missed` periods after its slot on the grid.
    pending_late_ns_ = missed * options_.period_ns;
  }
  next_deadline_ns_ = next_ns;
}

}  // namespace skillsynth::rt
