#include "receive_threads.hpp"

#include <sched.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include "skillsynth/base/monotonic_clock.hpp"

namespace skillsynth::rt::comms {

namespace {

bool isReceiveThread(const std::string& name) {
  return name == "recv" || name == "recvUC" || name == "recvMC";
}

/// One pass over /proc/self/task.
ReceiveThreads raiseOnce(int priority) {
  ReceiveThreads r;
  std::error_code ec;
  for (const auto& t : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    std::ifstream comm(t.path() / "comm");
    std::string name;
    if (!comm || !std::getline(comm, name) || !isReceiveThread(name)) {
      continue;
    }
    sched_param sp{};
    sp.sched_priority = priority;
    const auto tid = static_cast<pid_t>(std::stol(t.path().filename().string()));
    if (::sched_setscheduler(tid, SCHED_FIFO, &sp) != 0) {
      r.error = name + ": sched_setscheduler(SCHED_FIFO " + std::to_string(priority) +
                "): " + std::strerror(errno);
      continue;
    }
    ++r.raised;
  }
  return r;
}

}  // namespace

ReceiveThreads raiseReceiveThreads(int priority, std::int64_t wait_ns) {
  const std::int64_t give_up = base::monotonicNs() + wait_ns;
  ReceiveThreads r = raiseOnce(priority);
  while (r.raised == 0 && r.error.empty() && base::monotonicNs() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    r = raiseOnce(priority);
  }
  if (r.raised > 0) {
    // Cyclone starts recv and recvUC one after the other: a scan that ran
    // between the two found only the first, so look once more a little later.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    r = raiseOnce(priority);
  }
  return r;
}

}  // namespace skillsynth::rt::comms
