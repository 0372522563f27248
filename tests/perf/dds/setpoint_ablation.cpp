// setpoint_ablation: where the setpoint path's one-way time goes, against
// ddsperf measured in the same run (issue 10). Each variant runs a publisher
// (this process) and a subscriber (this program again, --role sub, a second
// process) over loopback DDS, --count samples at --rate Hz, and measures
//   one-way: publish stamp (taken just before dds_write) -> after dds_take in
//            the subscriber, CLOCK_MONOTONIC of this machine, p50/p99;
//   stages:  the same stamp -> the topic filter's entry, -> the listener's
//            entry (or the waitset's wake), -> after our ingress gate's
//            decision (admit in the filter or at the take, takeSetpoint);
//   write:   how long dds_write took on the publisher.
// Variant "ours" is the controller's setpoint path (JointSetpoint, the
// topics.c QoS, the topic filter running rt/comms' IngressGate, the take in
// a data-available listener into fixed buffers, the host's Writer); every
// other variant changes ONE thing of it towards ddsperf's ping/pong, except
// "ddsperf-like", which changes all of them at once (it should match ddsperf).
// Each round runs ddsperf ping/pong (listener, same rate and size, same
// configuration) before and after the variants; every ratio is to the mean
// of those two ddsperf one-way (RTT/2, as ddsperf prints it) medians.
// Set-up rows (Cyclone's configuration, receive-thread scheduling, CPU
// placement) change what ddsperf would run under as well, so each gets a
// ddsperf run of its own under the same set-up right after it ("p50 / that").
// Echo rows have the subscriber write each sample back from its take, and
// time our path the way ddsperf times itself: RTT/2.
// Measured, never asserted. docs/latency.md.

#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "AblationTypes.h"
#include "ingress_gate.hpp"
#include "skillsynth/base/monotonic_clock.hpp"
#include "skillsynth/host/dds/domain.hpp"
#include "skillsynth/host/dds/endpoints.hpp"
#include "skillsynth/host/dds/state_stats.hpp"
#include "skillsynth/proto/entity.hpp"
#include "skillsynth/proto/topics.h"
#include "test_dirs.hpp"

namespace {

namespace hd = skillsynth::host::dds;
namespace comms = skillsynth::rt::comms;
using skillsynth::base::monotonicNs;
using skillsynth::proto::checkDds;
using skillsynth::proto::Entity;
using skillsynth::proto::Qos;
using json = nlohmann::json;

constexpr const char* kUsage =
    "usage: setpoint_ablation [--variants LIST] [--count N] [--rate HZ] [--rounds N]\n"
    "                         [--domain N] [--no-ddsperf] [--markdown FILE] [--json FILE]\n"
    "                         [--list]\n"
    "Measures the setpoint path's one-way time (publish -> take, two processes over\n"
    "loopback DDS) for variants that each change one thing of our path, beside\n"
    "ddsperf ping/pong (listener) in the same round. Set CYCLONEDDS_URI (default:\n"
    "the project's config/dds/loopback.xml). Pin it with taskset (its children\n"
    "and ddsperf inherit the mask).\n"
    "  --variants LIST  comma-separated (default all but shm, which needs iox-roudi\n"
    "                   running; --list prints them)\n"
    "  --count N        samples measured per variant (default 2000)\n"
    "  --rate HZ        publish rate, also ddsperf's ping rate (default 500)\n"
    "  --rounds N       rounds; figures are medians over rounds (default 1)\n"
    "  --domain N       DDS domain id of the runs, shm the next (default random in 10..39, below "
    "the tests' 100 and up)\n"
    "  --no-ddsperf     skip the ddsperf reference (ratios are then not printed)\n"
    "  --markdown FILE  write the table as Markdown\n"
    "  --json FILE      write every figure as JSON\n"
    "  --list           print the variants and what each changes, then exit\n"
    "Set-up rows (configuration, SCHED_FIFO receive threads, CPU placement) also run\n"
    "ddsperf under their own set-up; SCHED_FIFO rows need CAP_SYS_NICE.\n";

enum class Type { kSetpoint, kSetpointKeyless, kOpaqueStringKey, kOpaqueKeyed, kOpaque };
enum class Take { kListener, kWaitset };

/// One row: our path with one knob turned.
struct Variant {
  std::string name;
  std::string change;  // what it changes from "ours"
  Type type = Type::kSetpoint;
  bool deadline = true;  // SKILLSYNTH_SETPOINT_DEADLINE_NS on writer and reader
  bool filter = true;    // dds_set_topic_filter_extended running the gate's admit
  bool gate = true;      // the IngressGate's checks (in the filter, or at the take)
  std::int32_t reader_depth = SKILLSYNTH_SETPOINT_READER_DEPTH;
  bool reliable = false;  // ddsperf's default
  Take take = Take::kListener;
  bool loan = false;        // dds_take with loaned samples (Cyclone's buffers)
  bool host_writer = true;  // host::dds::Domain + Writer, vs a bare participant + dds_write
  std::size_t payload = 0;  // opaque types: octets of payload (0: JointSetpoint's size)
  bool shm = false;         // Cyclone's iceoryx transport (needs iox-roudi running)
  // Set-up rows (Cyclone's configuration, its threads' scheduling, where the
  // processes run): they change what ddsperf would run under too, so each
  // such row gets a ddsperf run of its own with the same set-up (see
  // ownReference), beside the plain reference of the round.
  std::string config{};  // inside <Domain>: added to CYCLONEDDS_URI for pub, sub and ddsperf
  int recv_fifo = 0;     // >0: SCHED_FIFO priority this tool gives every receive thread
                         // (recv, recvUC, recvMC) of pub, sub and ddsperf ping and pong
  int sub_cpu = -1;      // >=0: the subscriber's (and ddsperf pong's) CPU
  // The subscriber writes each sample back from its take (on topic
  // "ablation_echo"), and the publisher's listener times the round trip:
  // RTT/2, what ddsperf prints, of our own path, beside the one-way time.
  bool echo = false;
  bool ownReference() const { return !config.empty() || recv_fifo > 0 || sub_cpu >= 0; }
};

std::vector<Variant> allVariants() {
  // Designated initialisers, in Variant's field order: each row names only
  // the knobs it turns.
  return {
      {.name = "ours", .change = "the controller's setpoint path"},
      {.name = "no-filter",
       .change = "no topic filter (the gate's admit runs at the take instead)",
       .filter = false},
      {.name = "no-gate",
       .change = "the filter accepts everything, no gate checks at all",
       .gate = false},
      {.name = "no-deadline", .change = "no deadline QoS (writer and reader)", .deadline = false},
      {.name = "depth-1", .change = "reader history KEEP_LAST 1 (not 8)", .reader_depth = 1},
      {.name = "reliable",
       .change = "reliable (ddsperf's default) instead of best effort",
       .reliable = true},
      {.name = "keyless",
       .change = "JointSetpoint's fields without the key",
       .type = Type::kSetpointKeyless},
      {.name = "opaque-string-key",
       .change = "an octet sequence of the same size under the same string key",
       .type = Type::kOpaqueStringKey},
      {.name = "opaque-int-key",
       .change = "ddsperf's KS shape: uint32 key + octet sequence, same size",
       .type = Type::kOpaqueKeyed},
      {.name = "opaque-keyless",
       .change = "a keyless octet sequence of the same size",
       .type = Type::kOpaque},
      {.name = "opaque-int-key-12",
       .change = "as opaque-int-key, 12 octets of payload",
       .type = Type::kOpaqueKeyed,
       .payload = 12},
      {.name = "waitset",
       .change = "take on a thread woken by a waitset, not in the listener",
       .take = Take::kWaitset},
      {.name = "loan",
       .change = "dds_take with loaned samples, not into our buffers",
       .loan = true},
      {.name = "bare-write",
       .change = "publisher: a bare participant + dds_write, not host::dds::Domain/Writer",
       .host_writer = false},
      {.name = "shm",
       .change = "as no-deadline (iceoryx refuses a deadline), over iceoryx shared memory",
       .deadline = false,
       .shm = true},
      {.name = "single-recv",
       .change = "one receive thread (recv, through a socket waitset), not recvUC for unicast data",
       .config = "<Internal><MultipleReceiveThreads>false</MultipleReceiveThreads></Internal>"},
      // Cyclone 0.10.2's configuration names only "recv" among the receive
      // threads (q_init.c check_thread_properties rejects recvUC and recvMC as
      // unknown), so the XML reaches the data's thread only with one of them.
      {.name = "recv-fifo-xml",
       .change = "single-recv with recv at SCHED_FIFO 70 by the XML (Threads/Thread/Scheduling)",
       .config = "<Internal><MultipleReceiveThreads>false</MultipleReceiveThreads></Internal>"
                 "<Threads><Thread Name=\"recv\"><Scheduling><Class>realtime</Class>"
                 "<Priority>70</Priority></Scheduling></Thread></Threads>"},
      {.name = "recvuc-fifo",
       .change = "recvUC (and recv) at SCHED_FIFO 70, set by this tool on the named threads",
       .recv_fifo = 70},
      {.name = "async-delivery",
       .change = "delivery through the dq.user thread (SynchronousDeliveryPriorityThreshold 1)",
       .config = "<Internal><SynchronousDeliveryPriorityThreshold>1"
                 "</SynchronousDeliveryPriorityThreshold></Internal>"},
      {.name = "split-cpus",
       .change = "the subscriber (and ddsperf's pong) on CPU 0, the publisher (ping) where pinned",
       .sub_cpu = 0},
      {.name = "split-recvuc-fifo",
       .change = "split-cpus and recvuc-fifo at once",
       .recv_fifo = 70,
       .sub_cpu = 0},
      {.name = "ours-rtt",
       .change = "ours, also timed as ddsperf times itself: echoed back, RTT/2",
       .echo = true},
      {.name = "ours-rtt-fifo",
       .change = "ours-rtt with every receive thread at SCHED_FIFO 70 (as recvuc-fifo)",
       .recv_fifo = 70,
       .echo = true},
      {.name = "ddsperf-like",
       .change =
           "all at once: KS shape, reliable, depth 1, no deadline, no filter/gate, bare write",
       .type = Type::kOpaqueKeyed,
       .deadline = false,
       .filter = false,
       .gate = false,
       .reader_depth = 1,
       .reliable = true,
       .host_writer = false},
      {.name = "ddsperf-like-rtt",
       .change = "ddsperf-like, echoed back and timed as RTT/2",
       .type = Type::kOpaqueKeyed,
       .deadline = false,
       .filter = false,
       .gate = false,
       .reader_depth = 1,
       .reliable = true,
       .host_writer = false,
       .echo = true},
  };
}

const dds_topic_descriptor_t* descriptorOf(Type t) {
  switch (t) {
    case Type::kSetpoint:
      return &skillsynth_proto_JointSetpoint_desc;
    case Type::kSetpointKeyless:
      return &skillsynth_perf_SetpointKeyless_desc;
    case Type::kOpaqueStringKey:
      return &skillsynth_perf_OpaqueStringKey_desc;
    case Type::kOpaqueKeyed:
      return &skillsynth_perf_OpaqueKeyed_desc;
    case Type::kOpaque:
      return &skillsynth_perf_Opaque_desc;
  }
  return nullptr;
}

/// Octets of payload that give an opaque sample JointSetpoint's serialised
/// size (XCDR1: string<31> 4+32 (max), 8+8+1(+3)+4, 3 * 256 doubles; the
/// sequence adds 4 octets of length), so only the type differs.
constexpr std::size_t kSetpointWireBytes = 4 + 32 + 8 + 8 + 4 + 4 + 3 * 32 * 8;

std::size_t payloadOf(const Variant& v) {
  if (v.payload != 0) {
    return v.payload;
  }
  switch (v.type) {
    case Type::kOpaqueStringKey:
      return kSetpointWireBytes - (4 + 10) - 8 - 4;  // "gifu_hand" key as sent
    case Type::kOpaqueKeyed:
      return kSetpointWireBytes - 4 - 4 - 8 - 4;
    case Type::kOpaque:
      return kSetpointWireBytes - 4 - 8 - 4;
    default:
      return 0;
  }
}

dds_qos_t* qosOf(const Variant& v, bool reader) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, v.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, reader ? v.reader_depth : 1);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  if (v.deadline) {
    dds_qset_deadline(q, SKILLSYNTH_SETPOINT_DEADLINE_NS);
  }
  return q;
}

constexpr const char* kRobot = "gifu_hand";
constexpr std::uint32_t kJoints = 16;

skillsynth::rt::SetpointLimits limits() {
  skillsynth::rt::SetpointLimits l;
  l.joint_count = kJoints;
  for (std::size_t j = 0; j < kJoints; ++j) {
    l.position_min_rad[j] = -3.0;
    l.position_max_rad[j] = 3.0;
    l.velocity_max_rad_s[j] = 10.0;
    l.current_max_a[j] = 5.0;
  }
  return l;
}

void fillSetpoint(skillsynth_proto_JointSetpoint& sp, std::uint64_t seq, std::int64_t stamp) {
  std::strncpy(sp.robot_id, kRobot, sizeof(sp.robot_id) - 1);
  sp.sequence_number = seq;
  sp.stamp_ns = stamp;
  sp.mode = skillsynth_proto_SETPOINT_MODE_POSITION;
  sp.joint_count = kJoints;
  for (std::size_t j = 0; j < kJoints; ++j) {
    sp.position_rad[j] = 0.1 + 1e-3 * static_cast<double>(seq % 100);
  }
}

/// For a shared-memory variant: this process's domain, the project's
/// configuration plus Cyclone's SharedMemory switch (0.10.2 also wants
/// volatile or transient-local, KEEP_LAST, no deadline, automatic liveliness,
/// ignore-local none on both ends, else it falls back to the network).
/// iceoryx registers a process with RouDi once: a second shared-memory
/// domain in the same process waits for RouDi forever. So the publisher's is
/// made once and kept, on a domain id of its own (domain + 1), which no
/// network-only variant uses.
dds_entity_t shmDomain(const Variant& v, std::uint32_t domain) {
  if (!v.shm) {
    return 0;
  }
  static dds_entity_t made = 0;
  if (made == 0) {
    const char* uri = std::getenv("CYCLONEDDS_URI");
    std::string config = uri != nullptr ? std::string(uri) + "," : std::string();
    config +=
        "<CycloneDDS><Domain Id=\"any\"><SharedMemory><Enable>true</Enable>"
        "<LogLevel>warn</LogLevel></SharedMemory></Domain></CycloneDDS>";
    made = checkDds(dds_create_domain(domain, config.c_str()), "dds_create_domain(SharedMemory)");
  }
  return made;
}

/// CYCLONEDDS_URI with a row's configuration added, while it lives: Cyclone
/// reads the variable when a participant makes its domain (this process's
/// publisher) and every child spawned meanwhile inherits it (the subscriber,
/// ddsperf).
class RowConfig {
 public:
  explicit RowConfig(const Variant& v) {
    if (v.config.empty()) {
      return;
    }
    const char* uri = std::getenv("CYCLONEDDS_URI");
    saved_ = uri != nullptr ? uri : "";
    const std::string added =
        "<CycloneDDS><Domain Id=\"any\">" + v.config + "</Domain></CycloneDDS>";
    ::setenv("CYCLONEDDS_URI", (saved_.empty() ? added : saved_ + "," + added).c_str(), 1);
    active_ = true;
  }
  ~RowConfig() {
    if (active_) {
      ::setenv("CYCLONEDDS_URI", saved_.c_str(), 1);
    }
  }
  RowConfig(const RowConfig&) = delete;
  RowConfig& operator=(const RowConfig&) = delete;

 private:
  std::string saved_;
  bool active_ = false;
};

/// Gives every Cyclone receive thread of process `pid` (recv, recvUC,
/// recvMC, found by name in /proc) SCHED_FIFO `prio`; how many it found.
/// Cyclone 0.10.2's XML cannot name recvUC or recvMC, so this is the only way
/// to raise them (and the same way for ddsperf's, which are not ours).
int fifoReceiveThreads(pid_t pid, int prio) {
  int n = 0;
  std::error_code ec;
  const std::filesystem::path tasks = "/proc/" + std::to_string(pid) + "/task";
  for (const auto& t : std::filesystem::directory_iterator(tasks, ec)) {
    std::ifstream comm(t.path() / "comm");
    std::string name;
    if (!comm || !std::getline(comm, name) ||
        (name != "recv" && name != "recvUC" && name != "recvMC")) {
      continue;
    }
    sched_param sp{};
    sp.sched_priority = prio;
    const pid_t tid = static_cast<pid_t>(std::stol(t.path().filename().string()));
    if (::sched_setscheduler(tid, SCHED_FIFO, &sp) != 0) {
      throw std::runtime_error("sched_setscheduler(" + name + ", SCHED_FIFO " +
                               std::to_string(prio) + "): " + std::strerror(errno));
    }
    ++n;
  }
  return n;
}

/// As fifoReceiveThreads once the receive threads have named themselves: a
/// thread Cyclone started takes its name ("recvUC") when it first runs, which
/// on a shared CPU can be after the participant is made, and a child may still
/// be making its domain. Waits up to 3 s for the first, then 20 ms for the
/// others (started one after the other).
int fifoReceiveThreadsOnceMade(pid_t pid, int prio) {
  const std::int64_t give_up = monotonicNs() + 3'000'000'000;
  while (fifoReceiveThreads(pid, prio) == 0 && monotonicNs() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return fifoReceiveThreads(pid, prio);
}

// ---------------------------------------------------------------- subscriber

/// The subscriber's per-sample stamps (ns after the publish stamp).
struct Stages {
  std::vector<std::int64_t> filter, wake, take, gate;
};

struct Sub {
  Variant v;
  comms::IngressGate gate{kRobot, limits(), comms::IngressRates{}};
  Entity reader;
  Entity echo_writer;                         // Variant::echo
  std::atomic<std::int64_t> filter_stamp{0};  // the stamp of the sample the filter saw
  std::atomic<std::int64_t> filter_ns{0};     // and when
  std::int64_t wake_ns = 0;
  std::array<char, 16> taker{};  // the name of the thread that took (recvUC, shm monitor, ...)
  int taker_policy = -1;         // and its scheduling policy (SCHED_OTHER, SCHED_FIFO)
  Stages st;
  std::size_t wanted = 0;
  std::size_t seen = 0;
  std::atomic<bool> done{false};
  skillsynth_proto_JointSetpoint shadow{};  // what the gate checks for an opaque type
  std::array<std::uint8_t, 4096> buf{};     // one sample of any variant's type
};

/// The publish stamp and (for setpoint types) the setpoint in `sample`.
std::int64_t stampIn(Type type, const void* sample, const skillsynth_proto_JointSetpoint** sp) {
  *sp = nullptr;
  switch (type) {
    case Type::kSetpoint:
      *sp = static_cast<const skillsynth_proto_JointSetpoint*>(sample);
      return (*sp)->stamp_ns;
    case Type::kSetpointKeyless:
      // Same layout as JointSetpoint (static_assert below).
      *sp = static_cast<const skillsynth_proto_JointSetpoint*>(sample);
      return (*sp)->stamp_ns;
    case Type::kOpaqueStringKey:
      return static_cast<const skillsynth_perf_OpaqueStringKey*>(sample)->stamp_ns;
    case Type::kOpaqueKeyed:
      return static_cast<const skillsynth_perf_OpaqueKeyed*>(sample)->stamp_ns;
    case Type::kOpaque:
      return static_cast<const skillsynth_perf_Opaque*>(sample)->stamp_ns;
  }
  return 0;
}
std::int64_t stampOf(const Sub& s, const void* sample, const skillsynth_proto_JointSetpoint** sp) {
  return stampIn(s.v.type, sample, sp);
}
static_assert(sizeof(skillsynth_perf_SetpointKeyless) == sizeof(skillsynth_proto_JointSetpoint));
static_assert(offsetof(skillsynth_perf_SetpointKeyless, stamp_ns) ==
              offsetof(skillsynth_proto_JointSetpoint, stamp_ns));

/// The setpoint the gate judges: the sample's own, or (opaque types) a
/// stand-in with a fresh sequence, so the gate's work is the same in every row.
const skillsynth_proto_JointSetpoint& gateInput(Sub& s, const skillsynth_proto_JointSetpoint* sp,
                                                std::int64_t stamp) {
  if (sp != nullptr) {
    return *sp;
  }
  fillSetpoint(s.shadow, static_cast<std::uint64_t>(stamp), stamp);
  return s.shadow;
}

bool subFilter(const void* sample, const dds_sample_info_t* info, void* arg) {
  const std::int64_t now = monotonicNs();
  auto& s = *static_cast<Sub*>(arg);
  const skillsynth_proto_JointSetpoint* sp = nullptr;
  const std::int64_t stamp = stampOf(s, sample, &sp);
  s.filter_ns.store(now, std::memory_order_relaxed);
  s.filter_stamp.store(stamp, std::memory_order_release);
  if (!s.v.gate) {
    return true;
  }
  return s.gate.admitSetpoint(gateInput(s, sp, stamp), info->publication_handle, now);
}

void takeAll(Sub& s) {
  for (;;) {
    void* ptr = s.v.loan ? nullptr : s.buf.data();
    dds_sample_info_t info{};
    const dds_return_t n = dds_take(s.reader.get(), &ptr, &info, 1, 1);
    if (n <= 0) {
      return;
    }
    const std::int64_t taken = monotonicNs();
    if (s.taker[0] == '\0') {
      (void)pthread_getname_np(pthread_self(), s.taker.data(), s.taker.size());
      s.taker_policy = ::sched_getscheduler(0);
    }
    if (info.valid_data) {
      const skillsynth_proto_JointSetpoint* sp = nullptr;
      const std::int64_t stamp = stampOf(s, ptr, &sp);
      bool accepted = true;
      if (s.v.gate) {
        const skillsynth_proto_JointSetpoint& in = gateInput(s, sp, stamp);
        if (!s.v.filter) {
          accepted = s.gate.admitSetpoint(in, info.publication_handle, taken);
        }
        if (accepted) {
          skillsynth::rt::Setpoint setpoint;
          setpoint.sequence = in.sequence_number;
          setpoint.stamp_ns = in.stamp_ns;
          setpoint.mode = static_cast<skillsynth::rt::SetpointMode>(in.mode);
          setpoint.joint_count = in.joint_count;
          std::memcpy(setpoint.position_rad.data(), in.position_rad, sizeof(in.position_rad));
          std::memcpy(setpoint.velocity_rad_s.data(), in.velocity_rad_s, sizeof(in.velocity_rad_s));
          std::memcpy(setpoint.feedforward_a.data(), in.feedforward_a, sizeof(in.feedforward_a));
          accepted = s.gate.takeSetpoint(setpoint, info.publication_handle);
        }
      }
      const std::int64_t gated = monotonicNs();
      // The first samples may predate the subscriber's match: skip a few.
      if (++s.seen > 20 && s.st.take.size() < s.wanted) {
        s.st.take.push_back(taken - stamp);
        s.st.gate.push_back(accepted ? gated - stamp : -1);
        s.st.wake.push_back(s.wake_ns - stamp);
        if (s.v.filter && s.filter_stamp.load(std::memory_order_acquire) == stamp) {
          s.st.filter.push_back(s.filter_ns.load(std::memory_order_relaxed) - stamp);
        }
        if (s.st.take.size() >= s.wanted) {
          s.done.store(true, std::memory_order_release);
        }
      }
      if (s.v.echo) {
        // Back to the publisher, from the take, as ddsperf's pong answers
        // from its listener.
        (void)dds_write(s.echo_writer.get(), ptr);
      }
    }
    if (s.v.loan) {
      (void)dds_return_loan(s.reader.get(), &ptr, n);
    }
  }
}

/// Whether this process mapped Cyclone's security plugins (it must not).
bool securityLoaded() {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    if (line.find("libdds_security") != std::string::npos) {
      return true;
    }
  }
  return false;
}

int runSub(const Variant& v, std::uint32_t domain, std::size_t count, double timeout_s) {
  auto s = std::make_unique<Sub>();
  s->v = v;
  s->wanted = count;
  (void)shmDomain(v, domain);
  const Entity pp(dds_create_participant(domain, nullptr, nullptr), "dds_create_participant");
  const dds_entity_t topic = checkDds(
      dds_create_topic(pp.get(), descriptorOf(v.type), "ablation", nullptr, nullptr), "topic");
  if (v.filter) {
    dds_topic_filter f{};
    f.mode = DDS_TOPIC_FILTER_SAMPLE_SAMPLEINFO_ARG;
    f.arg = s.get();
    f.f.sample_sampleinfo_arg = subFilter;
    checkDds(dds_set_topic_filter_extended(topic, &f), "dds_set_topic_filter_extended");
  }
  const Qos qos(qosOf(v, true));
  if (v.echo) {
    const dds_entity_t echo_topic = checkDds(
        dds_create_topic(pp.get(), descriptorOf(v.type), "ablation_echo", nullptr, nullptr),
        "topic(echo)");
    const Qos wq(qosOf(v, false));
    s->echo_writer = Entity(dds_create_writer(pp.get(), echo_topic, wq.get(), nullptr),
                            "dds_create_writer(echo)");
  }
  dds_listener_t* listener = nullptr;
  if (v.take == Take::kListener) {
    listener = dds_create_listener(s.get());
    dds_lset_data_available(listener, [](dds_entity_t, void* arg) {
      auto& sub = *static_cast<Sub*>(arg);
      sub.wake_ns = monotonicNs();
      takeAll(sub);
    });
  }
  s->reader = Entity(dds_create_reader(pp.get(), topic, qos.get(), listener), "dds_create_reader");
  if (listener != nullptr) {
    dds_delete_listener(listener);
  }
  // The participant made the domain and its threads: raise them before any
  // sample can arrive (the publisher waits for "ready").
  const int fifo_threads =
      v.recv_fifo > 0 ? fifoReceiveThreadsOnceMade(::getpid(), v.recv_fifo) : 0;
  std::printf("ready\n");
  std::fflush(stdout);
  const std::int64_t give_up = monotonicNs() + static_cast<std::int64_t>(timeout_s * 1e9);
  if (v.take == Take::kWaitset) {
    const Entity ws(dds_create_waitset(pp.get()), "dds_create_waitset");
    const dds_entity_t cond = checkDds(dds_create_readcondition(s->reader.get(), DDS_ANY_STATE),
                                       "dds_create_readcondition");
    checkDds(dds_waitset_attach(ws.get(), cond, cond), "dds_waitset_attach");
    while (!s->done.load() && monotonicNs() < give_up) {
      std::array<dds_attach_t, 1> xs{};
      if (dds_waitset_wait(ws.get(), xs.data(), xs.size(), DDS_MSECS(100)) > 0) {
        s->wake_ns = monotonicNs();
        takeAll(*s);
      }
    }
  } else {
    while (!s->done.load() && monotonicNs() < give_up) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  s->reader.reset();  // waits for a listener call in progress
  const auto fig = [](const std::vector<std::int64_t>& xs) {
    std::vector<std::int64_t> ok;
    for (auto x : xs) {
      if (x >= 0) {
        ok.push_back(x);
      }
    }
    return hd::toJson(hd::latencyFigures(ok));
  };
  json out{{"filter", fig(s->st.filter)},
           {"wake", fig(s->st.wake)},
           {"take", fig(s->st.take)},
           {"gate", fig(s->st.gate)},
           {"rejected", std::count(s->st.gate.begin(), s->st.gate.end(), -1)},
           {"security_loaded", securityLoaded()},
           {"taker_thread", std::string(s->taker.data())},
           {"taker_fifo", s->taker_policy == SCHED_FIFO},
           {"fifo_threads", fifo_threads}};
  std::printf("%s\n", out.dump().c_str());
  return s->st.take.size() >= count ? 0 : 1;
}

// ----------------------------------------------------------------- publisher

/// A child process with its stdout on a pipe.
struct Child {
  pid_t pid = -1;
  int out = -1;
};

/// `cpu` >= 0: the child runs on that CPU alone (else it inherits our mask).
Child spawn(const std::vector<std::string>& args, bool capture, int cpu = -1) {
  int fds[2] = {-1, -1};
  if (capture && ::pipe(fds) != 0) {
    throw std::runtime_error("pipe failed");
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    throw std::runtime_error("fork failed");
  }
  if (pid == 0) {
    if (cpu >= 0) {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(cpu, &set);
      if (::sched_setaffinity(0, sizeof(set), &set) != 0) {
        std::perror("sched_setaffinity");
        ::_exit(127);
      }
    }
    if (capture) {
      ::dup2(fds[1], STDOUT_FILENO);
      ::close(fds[0]);
      ::close(fds[1]);
    } else {
      const int null = ::open("/dev/null", O_WRONLY);
      ::dup2(null, STDOUT_FILENO);
    }
    std::vector<char*> argv;
    for (const auto& a : args) {
      argv.push_back(const_cast<char*>(a.c_str()));
    }
    argv.push_back(nullptr);
    ::execvp(argv[0], argv.data());
    std::perror(argv[0]);
    ::_exit(127);
  }
  if (capture) {
    ::close(fds[1]);
  }
  return {pid, capture ? fds[0] : -1};
}

std::string readLine(int fd) {
  std::string line;
  char c = 0;
  while (::read(fd, &c, 1) == 1 && c != '\n') {
    line.push_back(c);
  }
  return line;
}

std::string readAll(int fd) {
  std::string all;
  std::array<char, 4096> b{};
  ssize_t n = 0;
  while ((n = ::read(fd, b.data(), b.size())) > 0) {
    all.append(b.data(), static_cast<std::size_t>(n));
  }
  return all;
}

int waitFor(pid_t pid) {
  int status = 0;
  (void)::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

/// Whether iceoryx's RouDi daemon runs on this machine.
bool roudiRunning() {
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    std::ifstream comm(entry.path() / "comm");
    std::string name;
    if (comm && std::getline(comm, name) && name == "iox-roudi") {
      return true;
    }
  }
  return false;
}

double load1() {
  std::ifstream f("/proc/loadavg");
  double l = 0.0;
  f >> l;
  return l;
}

/// The publisher's samples, one type per variant.
class Publisher {
 public:
  Publisher(const Variant& v, std::uint32_t domain) : v_(v), payload_(payloadOf(v)) {
    (void)shmDomain(v, domain);
    const Qos qos(qosOf(v, false));
    if (v.host_writer && v.type == Type::kSetpoint) {
      // The host tools' own path: Domain (the shared participant and topics)
      // and Writer<Setpoint>, with this variant's QoS on a writer of its own
      // topic name, so only the wrapper differs.
      domain_.emplace(domain, "");
      pp_ = domain_->participant();
    } else {
      bare_ = Entity(dds_create_participant(domain, nullptr, nullptr), "dds_create_participant");
      pp_ = bare_.get();
    }
    const dds_entity_t topic = checkDds(
        dds_create_topic(pp_, descriptorOf(v.type), "ablation", nullptr, nullptr), "topic");
    writer_ = Entity(dds_create_writer(pp_, topic, qos.get(), nullptr), "dds_create_writer");
    payload_buf_.assign(payload_, 0x5a);
  }

  dds_entity_t participant() const { return pp_; }

  bool waitMatched(std::chrono::milliseconds timeout) const {
    const std::int64_t end = monotonicNs() + timeout.count() * 1'000'000;
    while (monotonicNs() < end) {
      dds_publication_matched_status_t st{};
      (void)dds_get_publication_matched_status(writer_.get(), &st);
      if (st.current_count > 0) {
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

  /// Publishes one sample stamped now; returns how long dds_write took, ns.
  std::int64_t publish(std::uint64_t seq) {
    const std::int64_t stamp = monotonicNs();
    dds_return_t rc = 0;
    switch (v_.type) {
      case Type::kSetpoint:
      case Type::kSetpointKeyless:
        fillSetpoint(sp_, seq, stamp);
        rc = dds_write(writer_.get(), &sp_);
        break;
      case Type::kOpaqueStringKey: {
        skillsynth_perf_OpaqueStringKey m{};
        std::strncpy(m.robot_id, kRobot, sizeof(m.robot_id) - 1);
        m.stamp_ns = stamp;
        m.payload = {static_cast<uint32_t>(payload_), static_cast<uint32_t>(payload_),
                     payload_buf_.data(), false};
        rc = dds_write(writer_.get(), &m);
        break;
      }
      case Type::kOpaqueKeyed: {
        skillsynth_perf_OpaqueKeyed m{};
        m.seq = static_cast<uint32_t>(seq);
        m.stamp_ns = stamp;
        m.payload = {static_cast<uint32_t>(payload_), static_cast<uint32_t>(payload_),
                     payload_buf_.data(), false};
        rc = dds_write(writer_.get(), &m);
        break;
      }
      case Type::kOpaque: {
        skillsynth_perf_Opaque m{};
        m.seq = static_cast<uint32_t>(seq);
        m.stamp_ns = stamp;
        m.payload = {static_cast<uint32_t>(payload_), static_cast<uint32_t>(payload_),
                     payload_buf_.data(), false};
        rc = dds_write(writer_.get(), &m);
        break;
      }
    }
    checkDds(rc, "dds_write");
    return monotonicNs() - stamp;
  }

 private:
  Variant v_;
  std::size_t payload_;
  std::optional<hd::Domain> domain_;
  Entity bare_;
  dds_entity_t pp_ = 0;
  Entity writer_;
  skillsynth_proto_JointSetpoint sp_{};
  std::vector<std::uint8_t> payload_buf_;
};

/// The publisher's side of an echo row: a reader of "ablation_echo" whose
/// listener records (now - stamp) / 2 per echoed sample, as ddsperf's ping
/// does (process_pong).
class EchoSink {
 public:
  EchoSink(dds_entity_t pp, const Variant& v) : type_(v.type) {
    const dds_entity_t topic = checkDds(
        dds_create_topic(pp, descriptorOf(v.type), "ablation_echo", nullptr, nullptr), "topic");
    const Qos qos(qosOf(v, true));
    dds_listener_t* l = dds_create_listener(this);
    dds_lset_data_available(l, [](dds_entity_t reader, void* arg) {
      auto& self = *static_cast<EchoSink*>(arg);
      for (;;) {
        void* ptr = self.buf_.data();
        dds_sample_info_t info{};
        if (dds_take(reader, &ptr, &info, 1, 1) <= 0) {
          return;
        }
        const std::int64_t now = monotonicNs();
        const skillsynth_proto_JointSetpoint* sp = nullptr;
        if (info.valid_data && self.half_rtt_.size() < self.half_rtt_.capacity()) {
          self.half_rtt_.push_back((now - stampIn(self.type_, ptr, &sp)) / 2);
        }
      }
    });
    half_rtt_.reserve(1 << 16);
    reader_ = Entity(dds_create_reader(pp, topic, qos.get(), l), "dds_create_reader(echo)");
    dds_delete_listener(l);
  }

  bool waitMatched(std::chrono::milliseconds timeout) const {
    const std::int64_t end = monotonicNs() + timeout.count() * 1'000'000;
    while (monotonicNs() < end) {
      dds_subscription_matched_status_t st{};
      (void)dds_get_subscription_matched_status(reader_.get(), &st);
      if (st.current_count > 0) {
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

  /// Stops the listener (dds_delete waits for a call in progress) and
  /// returns the half round trips, the first 20 (the match) dropped.
  std::vector<std::int64_t> finish() {
    reader_.reset();
    if (half_rtt_.size() > 20) {
      half_rtt_.erase(half_rtt_.begin(), half_rtt_.begin() + 20);
    }
    return half_rtt_;
  }

 private:
  Type type_;
  Entity reader_;
  std::vector<std::int64_t> half_rtt_;
  std::array<std::uint8_t, 4096> buf_{};
};

struct Options {
  std::vector<Variant> variants;
  std::size_t count = 2000;
  double rate_hz = 500.0;
  int rounds = 1;
  std::uint32_t domain = 0;
  bool ddsperf = true;
  std::string markdown, json_file;
};

/// One variant's run: its figures as JSON (empty on failure).
json runVariant(const char* self, const Options& base, const Variant& v) {
  Options o = base;
  if (v.shm) {
    o.domain = base.domain + 1;  // see shmDomain
  }
  const double timeout_s = static_cast<double>(o.count + 200) / o.rate_hz + 10.0;
  const RowConfig config(v);
  Child sub =
      spawn({self, "--role", "sub", "--variants", v.name, "--domain", std::to_string(o.domain),
             "--count", std::to_string(o.count), "--timeout", std::to_string(timeout_s)},
            true, v.sub_cpu);
  if (readLine(sub.out) != "ready") {
    waitFor(sub.pid);
    return {};
  }
  Publisher pub(v, o.domain);
  if (v.recv_fifo > 0) {
    (void)fifoReceiveThreadsOnceMade(::getpid(), v.recv_fifo);
  }
  std::optional<EchoSink> echo;
  if (v.echo) {
    echo.emplace(pub.participant(), v);
  }
  if (!pub.waitMatched(std::chrono::seconds(10))) {
    ::kill(sub.pid, SIGTERM);
    waitFor(sub.pid);
    std::fprintf(stderr, "setpoint_ablation: %s: the subscriber never matched\n", v.name.c_str());
    return {};
  }
  if (echo && !echo->waitMatched(std::chrono::seconds(10))) {
    ::kill(sub.pid, SIGTERM);
    waitFor(sub.pid);
    std::fprintf(stderr, "setpoint_ablation: %s: the echo never matched\n", v.name.c_str());
    return {};
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // its side of the match
  const double l0 = load1();
  const auto period = static_cast<std::int64_t>(1e9 / o.rate_hz);
  std::int64_t next = monotonicNs();
  const std::size_t total = o.count + 200;  // the skipped first ones and some loss
  std::vector<std::int64_t> write_ns;
  write_ns.reserve(total);
  for (std::size_t k = 1; k <= total; ++k) {
    // Nothing but the write between two sleeps (no system call): on one CPU
    // the subscriber runs when this thread sleeps, so work here would count
    // in the one-way time (ddsperf's pinger, too, writes and waits).
    write_ns.push_back(pub.publish(k));
    next += period;
    std::this_thread::sleep_until(
        std::chrono::steady_clock::time_point(std::chrono::nanoseconds(next)));
  }
  const std::string out = readAll(sub.out);
  ::close(sub.out);
  const int rc = waitFor(sub.pid);
  json r;
  try {
    r = json::parse(out.substr(out.find('{')));
  } catch (const std::exception&) {
    std::fprintf(stderr, "setpoint_ablation: %s: no figures from the subscriber (exit %d)\n",
                 v.name.c_str(), rc);
    return {};
  }
  r["write"] = hd::toJson(hd::latencyFigures(write_ns));
  if (echo) {
    r["rtt_half"] = hd::toJson(hd::latencyFigures(echo->finish()));
  }
  r["load"] = {l0, load1()};
  return r;
}

/// ddsperf's reference: p50 and p99 of its one-way time.
struct Reference {
  double p50_us = 0.0;
  double p99_us = 0.0;
};

/// ddsperf ping/pong in listener mode on the run's domain. ddsperf prints
/// RTT/2 already (0.10.2 ddsperf.c, process_pong: update_roundtrip with
/// (tnow - source_timestamp) / 2), so its figures are one-way as printed:
/// the medians of its per-second p50 and p99 lines (the first, with
/// discovery, dropped). `setup`: a set-up row whose configuration,
/// receive-thread scheduling and pong CPU ddsperf gets too (else the plain
/// reference).
std::optional<Reference> runDdsperf(const Options& o, const Variant* setup = nullptr) {
  const double secs = std::max(5.0, static_cast<double>(o.count) / o.rate_hz);
  const std::string d = std::to_string(o.domain);
  const Variant plain{};
  const Variant& v = setup != nullptr ? *setup : plain;
  const RowConfig config(v);
  Child pong = spawn(
      {"ddsperf", "-D", std::to_string(static_cast<int>(secs) + 2), "-i", d, "pong", "listener"},
      false, v.sub_cpu);
  Child ping =
      spawn({"ddsperf", "-D", std::to_string(static_cast<int>(secs)), "-i", d, "ping",
             std::to_string(static_cast<int>(o.rate_hz)) + "Hz", "size", "832", "listener"},
            true);
  if (v.recv_fifo > 0) {
    const int n = fifoReceiveThreadsOnceMade(pong.pid, v.recv_fifo) +
                  fifoReceiveThreadsOnceMade(ping.pid, v.recv_fifo);
    if (n < 2) {
      std::fprintf(stderr, "setpoint_ablation: ddsperf: %d receive threads raised\n", n);
    }
  }
  const std::string text = readAll(ping.out);
  ::close(ping.out);
  waitFor(ping.pid);
  waitFor(pong.pid);
  static const std::regex line(
      R"(size \d+ mean [\d.]+us min [\d.]+us 50% ([\d.]+)us 90% [\d.]+us 99% ([\d.]+)us)");
  std::vector<double> p50, p99;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), line); it != std::sregex_iterator();
       ++it) {
    p50.push_back(std::stod((*it)[1]));
    p99.push_back(std::stod((*it)[2]));
  }
  if (p50.size() > 1) {
    p50.erase(p50.begin());
    p99.erase(p99.begin());
  }
  if (p50.empty()) {
    return std::nullopt;
  }
  const auto mid = [](std::vector<double> xs) {
    std::sort(xs.begin(), xs.end());
    return xs[xs.size() / 2];
  };
  return Reference{mid(p50), mid(p99)};
}

double median(std::vector<double> xs) {
  if (xs.empty()) {
    return std::nan("");
  }
  std::sort(xs.begin(), xs.end());
  const std::size_t n = xs.size();
  return n % 2 == 1 ? xs[n / 2] : 0.5 * (xs[n / 2 - 1] + xs[n / 2]);
}

int runAll(const char* self, const Options& o) {
  json all = json::object();
  all["rounds"] = json::array();
  std::vector<double> ref, ref99;
  std::map<std::string, std::vector<json>> per;
  std::vector<double> loads;
  for (int r = 1; r <= o.rounds; ++r) {
    json round = json::object();
    std::optional<double> one_way;
    if (o.ddsperf) {
      const double l = load1();
      const auto got = runDdsperf(o);
      loads.push_back(l);
      if (got) {
        one_way = got->p50_us;
        ref.push_back(got->p50_us);
        ref99.push_back(got->p99_us);
        round["ddsperf"] = {{"p50_us", got->p50_us}, {"p99_us", got->p99_us}, {"load", l}};
      }
      std::fprintf(
          stderr, "round %d: ddsperf ping/pong listener one-way p50 %.1f p99 %.1f us (load %.2f)\n",
          r, got ? got->p50_us : -1.0, got ? got->p99_us : -1.0, l);
    }
    // Each round starts at another row: the load drifts within a round, and
    // a fixed order would charge the drift to the same rows every time.
    const std::size_t shift =
        (static_cast<std::size_t>(r - 1) * o.variants.size()) / static_cast<std::size_t>(o.rounds);
    for (std::size_t k = 0; k < o.variants.size(); ++k) {
      const Variant& v = o.variants[(k + shift) % o.variants.size()];
      json f = runVariant(self, o, v);
      if (f.is_null()) {
        continue;
      }
      if (one_way) {
        f["ratio"] = f["take"]["p50_us"].get<double>() / *one_way;
      }
      if (f.contains("rtt_half")) {
        std::fprintf(stderr, "round %d: %-18s RTT/2 p50 %6.1f p99 %7.1f us (%zu echoes)\n", r,
                     v.name.c_str(), f["rtt_half"]["p50_us"].get<double>(),
                     f["rtt_half"]["p99_us"].get<double>(),
                     f["rtt_half"]["count"].get<std::size_t>());
      }
      loads.push_back(f["load"][0].get<double>());
      std::fprintf(stderr,
                   "round %d: %-18s take p50 %6.1f p99 %7.1f us  write p50 %5.1f  wake %5.1f  "
                   "filter %5.1f  gate %5.1f  ratio %.2f  (load %.2f)\n",
                   r, v.name.c_str(), f["take"]["p50_us"].get<double>(),
                   f["take"]["p99_us"].get<double>(), f["write"]["p50_us"].get<double>(),
                   f["wake"]["p50_us"].get<double>(), f["filter"]["p50_us"].get<double>(),
                   f["gate"]["p50_us"].get<double>(), f.value("ratio", 0.0),
                   f["load"][0].get<double>());
      std::fprintf(stderr, "round %d: %-18s taken on thread '%s' (%s, %d receive threads raised)\n",
                   r, v.name.c_str(), f.value("taker_thread", std::string()).c_str(),
                   f.value("taker_fifo", false) ? "SCHED_FIFO" : "not SCHED_FIFO",
                   f.value("fifo_threads", 0));
      if (o.ddsperf && v.ownReference()) {
        // ddsperf under the row's own set-up, right after it: what the same
        // configuration, scheduling or placement gives the reference.
        const double l = load1();
        const auto same = runDdsperf(o, &v);
        if (same) {
          f["ddsperf_same"] = {{"p50_us", same->p50_us}, {"p99_us", same->p99_us}, {"load", l}};
          f["ratio_same"] = f["take"]["p50_us"].get<double>() / same->p50_us;
        }
        std::fprintf(stderr,
                     "round %d: %-18s ddsperf with the same set-up: one-way p50 %.1f p99 %.1f us, "
                     "ratio %.2f (load %.2f)\n",
                     r, v.name.c_str(), same ? same->p50_us : -1.0, same ? same->p99_us : -1.0,
                     f.value("ratio_same", 0.0), l);
      }
      if (f.value("security_loaded", false)) {
        std::fprintf(stderr, "setpoint_ablation: %s: the security plugins were loaded\n",
                     v.name.c_str());
      }
      round[v.name] = f;
      per[v.name].push_back(f);
    }
    if (o.ddsperf) {
      // The reference again at the round's end: the load drifts within a
      // round, so each ratio is to the mean of the two.
      const double l = load1();
      const auto got = runDdsperf(o);
      std::fprintf(stderr, "round %d: ddsperf again: one-way p50 %.1f p99 %.1f us (load %.2f)\n", r,
                   got ? got->p50_us : -1.0, got ? got->p99_us : -1.0, l);
      if (got && one_way) {
        ref.back() = 0.5 * (ref.back() + got->p50_us);
        ref99.back() = 0.5 * (ref99.back() + got->p99_us);
        round["ddsperf_end"] = {{"p50_us", got->p50_us}, {"p99_us", got->p99_us}, {"load", l}};
        for (const Variant& v : o.variants) {
          if (round.contains(v.name)) {
            round[v.name]["ratio"] = round[v.name]["take"]["p50_us"].get<double>() / ref.back();
            per[v.name].back()["ratio"] = round[v.name]["ratio"];
            if (round[v.name].contains("rtt_half")) {
              round[v.name]["ratio_rtt"] =
                  round[v.name]["rtt_half"]["p50_us"].get<double>() / ref.back();
              per[v.name].back()["ratio_rtt"] = round[v.name]["ratio_rtt"];
            }
          }
        }
      }
    }
    all["rounds"].push_back(round);
  }
  // The table: medians over rounds.
  std::ostringstream md;
  md << "| variant | what it changes | take p50 | take p99 | p50 / ddsperf | write p50 | wake p50 "
        "| filter p50 | gate p50 | ddsperf, same set-up | p50 / that | RTT/2 p50 | RTT/2 / ddsperf "
        "|\n| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | "
        "---: "
        "|\n";
  const auto fmt = [](double x) {
    char b[32];
    std::snprintf(b, sizeof(b), x > 0 ? "%.1f" : "-", x);
    return std::string(b);
  };
  for (const Variant& v : o.variants) {
    const auto& rs = per[v.name];
    if (rs.empty()) {
      continue;
    }
    const auto med = [&](const char* part, const char* q) {
      std::vector<double> xs;
      for (const auto& f : rs) {
        if (f[part]["count"].get<std::size_t>() > 0) {
          xs.push_back(f[part][q].get<double>());
        }
      }
      return xs.empty() ? 0.0 : median(xs);
    };
    std::vector<double> ratios;
    for (const auto& f : rs) {
      if (f.contains("ratio")) {
        ratios.push_back(f["ratio"].get<double>());
      }
    }
    char ratio[32] = "-";
    if (!ratios.empty()) {
      std::snprintf(ratio, sizeof(ratio), "%.2f", median(ratios));
    }
    // Set-up rows: ddsperf under the same set-up, and the ratio to it.
    std::vector<double> same, ratios_same;
    for (const auto& f : rs) {
      if (f.contains("ratio_same")) {
        same.push_back(f["ddsperf_same"]["p50_us"].get<double>());
        ratios_same.push_back(f["ratio_same"].get<double>());
      }
    }
    char ratio_same[32] = "-";
    if (!ratios_same.empty()) {
      std::snprintf(ratio_same, sizeof(ratio_same), "%.2f", median(ratios_same));
    }
    // Echo rows: our path timed as ddsperf times itself.
    std::vector<double> ratios_rtt;
    for (const auto& f : rs) {
      if (f.contains("ratio_rtt")) {
        ratios_rtt.push_back(f["ratio_rtt"].get<double>());
      }
    }
    char ratio_rtt[32] = "-";
    if (!ratios_rtt.empty()) {
      std::snprintf(ratio_rtt, sizeof(ratio_rtt), "%.2f", median(ratios_rtt));
    }
    const double rtt = rs.front().contains("rtt_half") ? med("rtt_half", "p50_us") : 0.0;
    md << "| `" << v.name << "` | " << v.change << " | " << fmt(med("take", "p50_us")) << " | "
       << fmt(med("take", "p99_us")) << " | " << ratio << " | " << fmt(med("write", "p50_us"))
       << " | " << fmt(med("wake", "p50_us")) << " | " << fmt(med("filter", "p50_us")) << " | "
       << fmt(med("gate", "p50_us")) << " | " << fmt(same.empty() ? 0.0 : median(same)) << " | "
       << ratio_same << " | " << fmt(rtt) << " | " << ratio_rtt << " |\n";
  }
  if (!ref.empty()) {
    md << "| ddsperf | ping/pong listener, as printed (RTT/2) | " << fmt(median(ref)) << " | "
       << fmt(median(ref99)) << " | 1.00 | | | | | | | | |\n";
  }
  if (!loads.empty()) {
    md << "\n"
       << o.rounds << " round(s), " << o.count << " samples at " << o.rate_hz
       << " Hz per variant; 1-minute load " << *std::min_element(loads.begin(), loads.end()) << "-"
       << *std::max_element(loads.begin(), loads.end()) << "; us, medians over rounds.\n";
  }
  std::cout << md.str();
  if (!o.markdown.empty()) {
    std::ofstream(o.markdown) << md.str();
  }
  if (!o.json_file.empty()) {
    std::ofstream(o.json_file) << all.dump(1) << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::string role = "pub";
  std::string names;
  double timeout_s = 60.0;
  bool list = false;
  bool domain_set = false;
  const auto bad = [&](const std::string& what) {
    std::fprintf(stderr, "setpoint_ablation: %s\n%s", what.c_str(), kUsage);
    return 2;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::optional<std::string> {
      if (i + 1 >= argc) {
        return std::nullopt;
      }
      return std::string(argv[++i]);
    };
    const auto number = [&](double lo, double hi) -> std::optional<double> {
      const auto s = value();
      if (!s) {
        return std::nullopt;
      }
      char* end = nullptr;
      const double x = std::strtod(s->c_str(), &end);
      if (end == s->c_str() || *end != '\0' || !(x >= lo && x <= hi)) {
        return std::nullopt;
      }
      return x;
    };
    std::optional<double> x;
    if (a == "-h" || a == "--help") {
      std::printf("%s", kUsage);
      return 0;
    } else if (a == "--list") {
      list = true;
    } else if (a == "--no-ddsperf") {
      o.ddsperf = false;
    } else if (a == "--variants" && (i + 1 < argc)) {
      names = argv[++i];
    } else if (a == "--role" && (i + 1 < argc)) {
      role = argv[++i];
    } else if (a == "--markdown" && (i + 1 < argc)) {
      o.markdown = argv[++i];
    } else if (a == "--json" && (i + 1 < argc)) {
      o.json_file = argv[++i];
    } else if (a == "--count") {
      if (!(x = number(1, 1e7))) return bad("--count: a whole number >= 1");
      o.count = static_cast<std::size_t>(*x);
    } else if (a == "--rate") {
      if (!(x = number(1, 10000))) return bad("--rate: Hz in 1..10000");
      o.rate_hz = *x;
    } else if (a == "--rounds") {
      if (!(x = number(1, 100))) return bad("--rounds: 1..100");
      o.rounds = static_cast<int>(*x);
    } else if (a == "--domain") {
      if (!(x = number(0, 231))) return bad("--domain: 0..231 (shm uses the next id)");
      o.domain = static_cast<std::uint32_t>(*x);
      domain_set = true;
    } else if (a == "--timeout") {
      if (!(x = number(1, 3600))) return bad("--timeout: seconds 1..3600");
      timeout_s = *x;
    } else {
      return bad("unknown or incomplete argument '" + a + "'");
    }
  }
  const auto every = allVariants();
  if (list) {
    for (const auto& v : every) {
      std::printf("%-18s %s\n", v.name.c_str(), v.change.c_str());
    }
    return 0;
  }
  if (names.empty()) {
    // Not shm: it needs iox-roudi (Debian iceoryx), and without it Cyclone
    // waits for it forever.
    for (const auto& v : every) {
      if (!v.shm) {
        o.variants.push_back(v);
      }
    }
  } else {
    std::stringstream ss(names);
    std::string n;
    while (std::getline(ss, n, ',')) {
      const auto it =
          std::find_if(every.begin(), every.end(), [&](const Variant& v) { return v.name == n; });
      if (it == every.end()) {
        return bad("--variants: unknown variant '" + n + "' (see --list)");
      }
      o.variants.push_back(*it);
    }
  }
  for (const auto& v : o.variants) {
    if (v.shm && role == "pub" && !roudiRunning()) {
      std::fprintf(stderr,
                   "setpoint_ablation: variant shm needs iox-roudi running (Debian iceoryx)\n");
      return 2;
    }
  }
  if (std::getenv("CYCLONEDDS_URI") == nullptr) {
    ::setenv("CYCLONEDDS_URI",
             (std::string("file://") + skillsynth::test::sourceDir() + "/config/dds/loopback.xml")
                 .c_str(),
             1);
  }
  if (!domain_set) {
    o.domain = 10 + static_cast<std::uint32_t>(::getpid() % 30);
  }
  try {
    if (role == "sub") {
      return runSub(o.variants.at(0), o.domain, o.count, timeout_s);
    }
    if (role != "pub") {
      return bad("--role: pub or sub");
    }
    return runAll("/proc/self/exe", o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "setpoint_ablation: %s\n", e.what());
    return 1;
  }
}
