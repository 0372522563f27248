#include "skillsynth/rt/rt_setup.hpp"

#include <fcntl.h>
#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>

namespace skillsynth::rt {
namespace {

RtStepResult refused(RtStep step, int error, const std::string& what) {
  return RtStepResult{step, false, false, error, what + ": " + std::strerror(error)};
}

RtStepResult done(RtStep step, std::string detail) {
  return RtStepResult{step, true, false, 0, std::move(detail)};
}

}  // namespace

std::string_view toString(RtStep step) noexcept {
  switch (step) {
    case RtStep::kRtKernel:
      return "rt_kernel";
    case RtStep::kLockMemory:
      return "mlockall";
    case RtStep::kMallocTuning:
      return "mallopt";
    case RtStep::kCpuDmaLatency:
      return "cpu_dma_latency";
    case RtStep::kStackPrefault:
      return "stack_prefault";
    case RtStep::kSchedFifo:
      return "sched_fifo";
    case RtStep::kCpuAffinity:
      return "cpu_affinity";
    case RtStep::kOtherThreadsOffRtCpu:
      return "other_threads_off_rt_cpu";
  }
  return "unknown";
}

bool RtSetupReport::allOk() const noexcept {
  for (const RtStepResult& s : steps) {
    if (!s.ok) {
      return false;
    }
  }
  return true;
}

std::string RtSetupReport::describeFailures() const {
  std::string out;
  for (const RtStepResult& s : steps) {
    if (!s.ok) {
      out += std::string(toString(s.step)) + ": " + s.detail + "\n";
    }
  }
  return out;
}

RtStepResult checkRtKernel() {
  // PREEMPT_RT kernels expose /sys/kernel/realtime = 1; older ones only say
  // PREEMPT_RT (or "PREEMPT RT") in the version string.
  std::ifstream realtime("/sys/kernel/realtime");
  int flag = 0;
  if (realtime >> flag && flag == 1) {
    return done(RtStep::kRtKernel, "/sys/kernel/realtime = 1");
  }
  utsname uts{};
  if (::uname(&uts) == 0) {
    const std::string version = uts.version;
    if (version.find("PREEMPT_RT") != std::string::npos ||
        version.find("PREEMPT RT") != std::string::npos) {
      return done(RtStep::kRtKernel, std::string("uname -v: ") + uts.version);
    }
    return RtStepResult{
        RtStep::kRtKernel, false, false, 0,
        std::string("not a PREEMPT_RT kernel (no /sys/kernel/realtime; uname -v: ") + uts.version +
            ")"};
  }
  return refused(RtStep::kRtKernel, errno, "uname");
}

RtStepResult lockMemory() {
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    return refused(RtStep::kLockMemory, errno, "mlockall(MCL_CURRENT|MCL_FUTURE)");
  }
  return done(RtStep::kLockMemory, "mlockall(MCL_CURRENT|MCL_FUTURE)");
}

RtStepResult tuneMalloc() {
  // mallopt returns 1 on success, 0 on error (and does not always set errno).
  if (::mallopt(M_TRIM_THRESHOLD, -1) != 1) {
    return RtStepResult{RtStep::kMallocTuning, false, false, 0,
                        "mallopt(M_TRIM_THRESHOLD, -1) failed"};
  }
  if (::mallopt(M_MMAP_MAX, 0) != 1) {
    return RtStepResult{RtStep::kMallocTuning, false, false, 0, "mallopt(M_MMAP_MAX, 0) failed"};
  }
  return done(RtStep::kMallocTuning, "M_TRIM_THRESHOLD=-1, M_MMAP_MAX=0");
}

CpuDmaLatencyHold::~CpuDmaLatencyHold() {
  release();
}

RtStepResult CpuDmaLatencyHold::acquire() {
  release();
  const int fd = ::open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
  if (fd < 0) {
    return refused(RtStep::kCpuDmaLatency, errno, "open /dev/cpu_dma_latency");
  }
  // The PM QoS interface takes a binary s32 (or its ASCII hex); 0 = no C-state exit latency.
  const std::int32_t zero = 0;
  if (::write(fd, &zero, sizeof zero) != static_cast<ssize_t>(sizeof zero)) {
    const int error = errno;
    ::close(fd);
    return refused(RtStep::kCpuDmaLatency, error, "write 0 to /dev/cpu_dma_latency");
  }
  fd_ = fd;
  return done(RtStep::kCpuDmaLatency, "/dev/cpu_dma_latency held at 0 us");
}

void CpuDmaLatencyHold::release() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

RtStepResult prefaultStack(std::size_t bytes) {
  // A VLA-free way to touch `bytes` below the current frame: alloca the block
  // and write one byte per page; volatile keeps the compiler from dropping it.
  if (bytes == 0) {
    return RtStepResult{RtStep::kStackPrefault, true, true, 0, "not requested"};
  }
  const long page = ::sysconf(_SC_PAGESIZE);
  const std::size_t page_bytes = page > 0 ? static_cast<std::size_t>(page) : 4096U;
  auto* block = static_cast<volatile unsigned char*>(__builtin_alloca(bytes));
  for (std::size_t i = 0; i < bytes; i += page_bytes) {
    block[i] = 0;
  }
  block[bytes - 1] = 0;
  return done(RtStep::kStackPrefault, std::to_string(bytes / 1024) + " KiB touched");
}

RtStepResult setSchedFifo(int priority) {
  sched_param param{};
  param.sched_priority = priority;
  const int error = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &param);
  if (error != 0) {
    return refused(RtStep::kSchedFifo, error,
                   "pthread_setschedparam(SCHED_FIFO, " + std::to_string(priority) + ")");
  }
  return done(RtStep::kSchedFifo, "SCHED_FIFO priority " + std::to_string(priority));
}

RtStepResult setCpuAffinity(int cpu) {
  if (cpu < 0) {
    return RtStepResult{RtStep::kCpuAffinity, true, true, 0, "no CPU configured"};
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<unsigned>(cpu), &set);
  const int error = ::pthread_setaffinity_np(::pthread_self(), sizeof set, &set);
  if (error != 0) {
    return refused(RtStep::kCpuAffinity, error,
                   "pthread_setaffinity_np(cpu " + std::to_string(cpu) + ")");
  }
  return done(RtStep::kCpuAffinity, "pinned to CPU " + std::to_string(cpu));
}

RtStepResult keepOffCpu(int cpu) {
  constexpr RtStep kStep = RtStep::kOtherThreadsOffRtCpu;
  if (cpu < 0) {
    return RtStepResult{kStep, true, true, 0, "no RT CPU configured"};
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  if (const int error = ::pthread_getaffinity_np(::pthread_self(), sizeof set, &set); error != 0) {
    return refused(kStep, error, "pthread_getaffinity_np");
  }
  if (cpu >= CPU_SETSIZE || !CPU_ISSET(static_cast<unsigned>(cpu), &set)) {
    return RtStepResult{kStep, true, true, 0,
                        "CPU " + std::to_string(cpu) + " not in the process's mask already"};
  }
  CPU_CLR(static_cast<unsigned>(cpu), &set);
  if (CPU_COUNT(&set) == 0) {
    return RtStepResult{kStep, true, true, 0,
                        "no CPU but " + std::to_string(cpu) + " allowed: threads share it"};
  }
  if (const int error = ::pthread_setaffinity_np(::pthread_self(), sizeof set, &set); error != 0) {
    return refused(kStep, error, "pthread_setaffinity_np(all but cpu " + std::to_string(cpu) + ")");
  }
  return done(kStep, "other threads kept off CPU " + std::to_string(cpu) + " (" +
                         std::to_string(CPU_COUNT(&set)) + " CPUs left to them)");
}

RtSetupReport setUpProcess(const RtSetupOptions& options, CpuDmaLatencyHold& dma_hold) {
  RtSetupReport report;
  report.steps.push_back(checkRtKernel());
  if (options.lock_memory) {
    report.steps.push_back(lockMemory());
  } else {
    report.steps.push_back(RtStepResult{RtStep::kLockMemory, true, true, 0, "not requested"});
  }
  report.steps.push_back(tuneMalloc());
  if (options.hold_cpu_dma_latency) {
    report.steps.push_back(dma_hold.acquire());
  } else {
    report.steps.push_back(RtStepResult{RtStep::kCpuDmaLatency, true, true, 0, "not requested"});
  }
  if (options.other_threads_off_rt_cpu) {
    report.steps.push_back(keepOffCpu(options.cpu));
  } else {
    report.steps.push_back(
        RtStepResult{RtStep::kOtherThreadsOffRtCpu, true, true, 0, "not requested"});
  }
  return report;
}

RtSetupReport setUpRtThread(const RtSetupOptions& options) {
  RtSetupReport report;
  report.steps.push_back(prefaultStack(options.stack_prefault_bytes));
  report.steps.push_back(setSchedFifo(options.priority));
  report.steps.push_back(setCpuAffinity(options.cpu));
  return report;
}

}  // namespace skillsynth::rt
