#include "stop_signals.hpp"

#include <pthread.h>
#include <signal.h>
#include <time.h>

#include <cstring>
#include <stdexcept>
#include <string>

namespace skillsynth::rt::app {
namespace {

sigset_t stopSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

}  // namespace

void blockStopSignals() {
  const sigset_t set = stopSignals();
  if (const int err = pthread_sigmask(SIG_BLOCK, &set, nullptr); err != 0) {
    throw std::runtime_error(std::string("pthread_sigmask: ") + std::strerror(err));
  }
}

int waitForStopSignal(std::chrono::milliseconds timeout) {
  const sigset_t set = stopSignals();
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(timeout.count() / 1000);
  ts.tv_nsec = static_cast<long>((timeout.count() % 1000) * 1'000'000);
  const int sig = sigtimedwait(&set, nullptr, &ts);
  return sig > 0 ? sig : 0;
}

}  // namespace skillsynth::rt::app
