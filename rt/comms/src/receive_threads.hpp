#pragma once
// Cyclone DDS's receive threads (recv, recvUC, recvMC) of this process at
// SCHED_FIFO. With the listener take (SetpointTake::kListener) a setpoint is
// taken on the receive thread, so on a shared CPU its wait for that CPU is
// most of the setpoint path: woken by the host's send, a SCHED_OTHER receive
// thread runs when the scheduler lets it, a SCHED_FIFO one at once
// (docs/latency.md, setpoint_ablation's recvuc-fifo and ours-rtt-fifo rows).
// Cyclone 0.10.2's XML reaches only "recv" (Threads/Thread; its
// check_thread_properties refuses recvUC and recvMC as unknown threads), so
// the threads are found by name in /proc/self/task after the participant
// made them. Non-RT: called once at start-up, off the RT thread.

#include <cstdint>
#include <string>

namespace skillsynth::rt::comms {

struct ReceiveThreads {
  int raised = 0;     ///< receive threads now at the priority
  std::string error;  ///< why one was refused (empty: none was)
};

/// Gives every Cyclone receive thread of this process SCHED_FIFO `priority`
/// (1..99). A thread takes its name when it first runs, which on a busy CPU
/// may be after dds_create_participant returned: waits up to `wait_ns` for the
/// first, then 20 ms for the others (Cyclone starts them one after the other).
ReceiveThreads raiseReceiveThreads(int priority, std::int64_t wait_ns);

}  // namespace skillsynth::rt::comms
