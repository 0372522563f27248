#include "skillsynth/drivers/daq/fatal_signal_guard.hpp"

#include <array>
#include <atomic>
#include <csignal>
#include <mutex>

namespace skillsynth::drivers::daq {
namespace {

constexpr std::size_t kSlots = 16;

struct Registration {
  std::atomic<DaqDevice*> device{nullptr};
  std::atomic<comedi_insnlist*> list{nullptr};
};

std::array<Registration, kSlots> g_registrations;

// Signals after which the process is gone. The polite ones only when their
// disposition is the default, so a program that handles SIGTERM itself (and
// stops its loop cleanly) keeps doing so.
constexpr std::array<int, 5> kFatal{SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};
constexpr std::array<int, 4> kTerminating{SIGTERM, SIGINT, SIGHUP, SIGQUIT};

extern "C" void onFatalSignal(int signal) {
  for (Registration& r : g_registrations) {
    DaqDevice* device = r.device.load(std::memory_order_acquire);
    comedi_insnlist* list = r.list.load(std::memory_order_acquire);
    if (device != nullptr && list != nullptr) {
      (void)device->doInsnListFromRt(*list);
    }
  }
  // SA_RESETHAND restored the default action; the signal is blocked while
  // this handler runs, so the re-raise is delivered (and kills) on return.
  (void)std::raise(signal);
}

void install(int signal) {
  struct sigaction action {};
  action.sa_handler = onFatalSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  (void)sigaction(signal, &action, nullptr);
}

void installOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (const int s : kFatal) {
      install(s);
    }
    for (const int s : kTerminating) {
      struct sigaction current {};
      if (sigaction(s, nullptr, &current) == 0 && current.sa_handler == SIG_DFL &&
          (current.sa_flags & SA_SIGINFO) == 0) {
        install(s);
      }
    }
  });
}

}  // namespace

bool registerSafeOutput(DaqDevice& device, comedi_insnlist& list) noexcept {
  try {
    installOnce();
  } catch (...) {  // std::call_once may throw system_error; then nothing is guarded
    return false;
  }
  for (Registration& r : g_registrations) {
    DaqDevice* expected = nullptr;
    if (r.device.load() == nullptr) {
      r.list.store(&list, std::memory_order_release);
      if (r.device.compare_exchange_strong(expected, &device, std::memory_order_acq_rel)) {
        return true;
      }
    }
  }
  return false;
}

void unregisterSafeOutput(const DaqDevice& device) noexcept {
  for (Registration& r : g_registrations) {
    if (r.device.load(std::memory_order_acquire) == &device) {
      r.device.store(nullptr, std::memory_order_release);
      r.list.store(nullptr, std::memory_order_release);
    }
  }
}

}  // namespace skillsynth::drivers::daq
