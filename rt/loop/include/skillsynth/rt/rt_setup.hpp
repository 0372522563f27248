#pragma once
// Real-time set-up of the process and of the RT thread (docs/architecture.md, "Rules of
// the RT thread"). Each step returns a result instead of throwing, so the
// program can say which step was refused and why, and decide (--allow-non-rt)
// whether to run anyway. Everything here is start-up code: it may allocate.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace skillsynth::rt {

enum class RtStep : std::uint8_t {
  kRtKernel = 0,       ///< PREEMPT_RT kernel (/sys/kernel/realtime or uname -v)
  kLockMemory = 1,     ///< mlockall(MCL_CURRENT | MCL_FUTURE)
  kMallocTuning = 2,   ///< mallopt(M_TRIM_THRESHOLD, -1), mallopt(M_MMAP_MAX, 0)
  kCpuDmaLatency = 3,  ///< /dev/cpu_dma_latency opened and held at 0 us
  kStackPrefault = 4,  ///< touch the RT thread's stack (in the thread)
  kSchedFifo = 5,      ///< SCHED_FIFO at the configured priority (in the thread)
  kCpuAffinity = 6,    ///< pin the RT thread to the configured CPU (in the thread)
  /// Move the calling (main) thread off the RT CPU before any other thread
  /// exists: every thread it creates later (comms, Cyclone DDS's receive,
  /// timed-event and GC threads, the HAL's, the reference's) inherits that
  /// mask, so none of them competes with the RT thread for its CPU.
  kOtherThreadsOffRtCpu = 7,
};

[[nodiscard]] std::string_view toString(RtStep step) noexcept;

/// Outcome of one set-up step.
struct RtStepResult {
  RtStep step = RtStep::kRtKernel;
  bool ok = false;
  bool skipped = false;  ///< not requested (e.g. no CPU configured); counts as ok
  int error = 0;         ///< errno of the refused call, 0 otherwise
  std::string detail;    ///< what was done or why it was refused (errno text)
};

struct RtSetupOptions {
  int priority = 80;  ///< SCHED_FIFO priority of the RT thread
  int cpu = -1;       ///< CPU of the RT thread; -1 = no affinity
  std::size_t stack_prefault_bytes = std::size_t{256} * 1024;  ///< stack touched in the RT thread
  bool lock_memory = true;
  bool hold_cpu_dma_latency = true;
  /// Keep every other thread of the process off `cpu` (kOtherThreadsOffRtCpu).
  bool other_threads_off_rt_cpu = true;
};

/// The outcome of every step taken, in order.
struct RtSetupReport {
  std::vector<RtStepResult> steps{};

  /// True when no step was refused.
  [[nodiscard]] bool allOk() const noexcept;
  /// One line per refused step: "<step>: <detail>".
  [[nodiscard]] std::string describeFailures() const;
};

/// True when the running kernel is PREEMPT_RT; `detail` says how it was found.
[[nodiscard]] RtStepResult checkRtKernel();

/// mlockall(MCL_CURRENT | MCL_FUTURE): no page of the process is ever paged
/// out and every future mapping is populated when made.
[[nodiscard]] RtStepResult lockMemory();

/// Keeps freed heap memory in the process (no trimming) and serves every
/// allocation from the locked heap (no per-allocation mmap), so a start-up
/// allocation freed later cannot cause a page fault when reused.
[[nodiscard]] RtStepResult tuneMalloc();

/// Holds /dev/cpu_dma_latency at 0 us while alive (the kernel's PM QoS
/// request lasts as long as the file is open), keeping CPUs out of deep
/// C-states whose exit latency would add to the wake-up latency.
class CpuDmaLatencyHold {
 public:
  CpuDmaLatencyHold() = default;
  ~CpuDmaLatencyHold();
  CpuDmaLatencyHold(const CpuDmaLatencyHold&) = delete;
  CpuDmaLatencyHold& operator=(const CpuDmaLatencyHold&) = delete;

  /// Opens the file and writes a 32-bit 0. Non-RT.
  [[nodiscard]] RtStepResult acquire();
  /// Closes the file, ending the request. Idempotent.
  void release() noexcept;
  [[nodiscard]] bool held() const noexcept { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

/// Touches `bytes` of the calling thread's stack so its pages are resident
/// (with mlockall they then stay so). Call at the start of the RT thread.
[[nodiscard]] RtStepResult prefaultStack(std::size_t bytes);

/// Sets SCHED_FIFO at `priority` for the calling thread.
[[nodiscard]] RtStepResult setSchedFifo(int priority);

/// Pins the calling thread to `cpu`; a skipped (ok) result when cpu < 0.
[[nodiscard]] RtStepResult setCpuAffinity(int cpu);

/// Removes `cpu` from the calling thread's affinity mask, so the threads it
/// creates afterwards start on the other CPUs (Linux threads inherit their
/// creator's mask). Skipped (ok) when cpu < 0, when `cpu` is not in the mask
/// (an isolcpus box or a systemd CPUAffinity= already keeps it out) or when
/// no other CPU would remain.
[[nodiscard]] RtStepResult keepOffCpu(int cpu);

/// The process-wide steps, in order: RT kernel check, mlockall, mallopt,
/// /dev/cpu_dma_latency (held by `dma_hold`) and the calling thread moved off
/// the RT CPU. Call on the main thread before any other thread is created.
[[nodiscard]] RtSetupReport setUpProcess(const RtSetupOptions& options,
                                         CpuDmaLatencyHold& dma_hold);

/// The steps taken inside the RT thread: stack prefault, SCHED_FIFO, affinity.
[[nodiscard]] RtSetupReport setUpRtThread(const RtSetupOptions& options);

}  // namespace skillsynth::rt
