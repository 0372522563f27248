#include "skillsynth/rt/boxcheck/box_check.hpp"

#include <algorithm>
#include <charconv>
#include <exception>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "skillsynth/rt/boxcheck/cpu_list.hpp"
#include "skillsynth/rt/boxcheck/system_files.hpp"

namespace skillsynth::rt::boxcheck {
namespace {

constexpr const char* kBootFix =
    "add it to GRUB_CMDLINE_LINUX in /etc/default/grub, run update-grub and reboot "
    "(toolchain/deploy/README.md)";

CheckLine ok(std::string name, std::string detail) {
  return CheckLine{std::move(name), CheckStatus::kOk, std::move(detail), {}};
}
CheckLine warn(std::string name, std::string detail, std::string fix) {
  return CheckLine{std::move(name), CheckStatus::kWarn, std::move(detail), std::move(fix)};
}
CheckLine fail(std::string name, std::string detail, std::string fix) {
  return CheckLine{std::move(name), CheckStatus::kFail, std::move(detail), std::move(fix)};
}

std::string cpuPath(int cpu, std::string_view rest) {
  return "/sys/devices/system/cpu/cpu" + std::to_string(cpu) + "/" + std::string(rest);
}

std::optional<long> parseLong(std::string_view text) {
  long value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) {
    return std::nullopt;
  }
  return value;
}

std::string formatBitrate(double bit_s) {
  return std::to_string(static_cast<long>(bit_s));
}

// The state the checks share: what was read once.
struct Box {
  const BoxCheckInput& in;
  std::map<std::string, std::string> cmdline;
  std::vector<int> online;
  std::vector<int> isolated;  // from isolcpus=
  std::optional<ServiceUnit> unit;
  std::optional<UserAccount> user;
  bool dma_writable = false;
};

// The CPUs the power checks look at: the RT thread's, or all when unpinned.
std::vector<int> checkedCpus(const Box& box) {
  if (box.in.cpu >= 0) {
    return {box.in.cpu};
  }
  return box.online;
}

CheckLine checkRtKernel(const Box& box) {
  const std::string root = box.in.root;
  if (const auto realtime = readLine(root, "/sys/kernel/realtime"); realtime && *realtime == "1") {
    return ok("rt_kernel", "PREEMPT_RT (/sys/kernel/realtime = 1)");
  }
  const std::string release = readLine(root, "/proc/sys/kernel/osrelease").value_or("?");
  const std::string version = readLine(root, "/proc/sys/kernel/version").value_or("?");
  if (version.find("PREEMPT_RT") != std::string::npos ||
      version.find("PREEMPT RT") != std::string::npos) {
    return ok("rt_kernel", "PREEMPT_RT (" + release + " " + version + ")");
  }
  return fail("rt_kernel",
              "kernel " + release + " (" + version +
                  ") is not PREEMPT_RT (no /sys/kernel/realtime); skillsynth-rt refuses to run",
              "apt install " + std::string(rtKernelPackage()) +
                  ", reboot into it and check that uname -v says PREEMPT_RT");
}

CheckLine checkCpu(const Box& box) {
  const int cpu = box.in.cpu;
  if (cpu < 0) {
    return warn("cpu",
                "no CPU configured (cpu: -1): the RT thread is not pinned and shares every CPU "
                "(online: " +
                    formatCpuList(box.online) + ")",
                "set cpu: N in the robot description to a core reserved for it (isolcpus=N "
                "nohz_full=N rcu_nocbs=N on the kernel command line)");
  }
  if (!contains(box.online, cpu)) {
    return fail("cpu",
                "cpu " + std::to_string(cpu) + " is not online (online: " +
                    formatCpuList(box.online) + "); pinning the RT thread fails",
                "set cpu: in the robot description to one of " + formatCpuList(box.online));
  }
  // CPUAffinity= is only the mask the process starts with (the main and DDS
  // threads keep it; the RT thread sets its own, sched_setaffinity(2) is not
  // bounded by it); AllowedCPUs= is a cgroup cpuset, which does bound it.
  const auto unit_list = [](const std::optional<std::string>& value) {
    std::optional<std::vector<int>> cpus;
    if (value && !value->empty()) {
      std::string list = *value;
      std::replace(list.begin(), list.end(), ' ', ',');
      cpus = parseCpuList(list);
    }
    return cpus;
  };
  if (box.unit) {
    if (const auto allowed = unit_list(box.unit->allowed_cpus);
        allowed && !contains(*allowed, cpu)) {
      return fail("cpu",
                  "AllowedCPUs=" + *box.unit->allowed_cpus + " of " + box.unit->path +
                      " excludes cpu " + std::to_string(cpu) + ": pinning the RT thread fails",
                  "add " + std::to_string(cpu) + " to AllowedCPUs= (systemctl edit " +
                      box.in.unit_name + ")");
    }
    if (const auto start = unit_list(box.unit->cpu_affinity); start && contains(*start, cpu)) {
      return warn("cpu",
                  "RT thread on cpu " + std::to_string(cpu) +
                      ", but CPUAffinity=" + *box.unit->cpu_affinity +
                      " lets the non-RT threads (main, DDS) run there too",
                  "CPUAffinity= the housekeeping CPUs only, without " + std::to_string(cpu) +
                      " (systemctl edit " + box.in.unit_name + ")");
    }
  }
  return ok("cpu", "RT thread on cpu " + std::to_string(cpu) +
                       " (online: " + formatCpuList(box.online) + ")");
}

// isolcpus=, nohz_full=, rcu_nocbs=: each must name the RT CPU.
CheckLine checkBootParameter(const Box& box, const std::string& param, const std::string& why) {
  const std::string cpu = std::to_string(box.in.cpu);
  const auto it = box.cmdline.find(param);
  std::optional<std::vector<int>> cpus;
  if (it != box.cmdline.end()) {
    cpus = param == "isolcpus" ? parseIsolcpus(it->second) : parseCpuList(it->second);
  }
  if (cpus && contains(*cpus, box.in.cpu)) {
    return ok(param, param + "=" + it->second + " includes cpu " + cpu);
  }
  const std::string found =
      it == box.cmdline.end() ? "not on the kernel command line" : param + "=" + it->second;
  return warn(param, found + ": cpu " + cpu + " " + why,
              "boot with " + param + "=" + cpu + ": " + kBootFix);
}

CheckLine checkGovernor(const Box& box) {
  std::vector<int> no_cpufreq;
  std::vector<std::string> other;
  for (const int cpu : checkedCpus(box)) {
    const auto governor = readLine(box.in.root, cpuPath(cpu, "cpufreq/scaling_governor"));
    if (!governor) {
      no_cpufreq.push_back(cpu);
    } else if (*governor != "performance") {
      other.push_back("cpu" + std::to_string(cpu) + " " + *governor);
    }
  }
  if (!other.empty()) {
    std::string list;
    for (const std::string& o : other) {
      list += (list.empty() ? "" : ", ") + o;
    }
    return warn(
        "governor",
        "CPU frequency governor not performance (" + list + "): frequency changes add latency",
        "cpupower frequency-set -g performance (package linux-cpupower), or boot with "
        "cpufreq.default_governor=performance");
  }
  if (!no_cpufreq.empty()) {
    return warn("governor",
                "no cpufreq on cpu " + formatCpuList(no_cpufreq) +
                    ": the frequency is up to the firmware (or the hypervisor)",
                "make sure the BIOS runs the CPU at a fixed frequency (SpeedStep/Cool'n'Quiet "
                "and Turbo off) or load the cpufreq driver and set performance");
  }
  return ok("governor", "performance on cpu " + formatCpuList(checkedCpus(box)));
}

CheckLine checkSmt(const Box& box) {
  const auto active = readLine(box.in.root, "/sys/devices/system/cpu/smt/active");
  if (!active || *active != "1") {
    return ok("smt", active ? "SMT off (smt/active = " + *active + ")"
                            : "no SMT control (single thread per core)");
  }
  std::vector<int> siblings;
  for (const int cpu : checkedCpus(box)) {
    const auto list = readLine(box.in.root, cpuPath(cpu, "topology/thread_siblings_list"));
    const auto cpus = list ? parseCpuList(*list) : std::nullopt;
    for (const int s : cpus.value_or(std::vector<int>{})) {
      if (s != cpu) {
        siblings.push_back(s);
      }
    }
  }
  std::sort(siblings.begin(), siblings.end());
  siblings.erase(std::unique(siblings.begin(), siblings.end()), siblings.end());
  if (box.in.cpu >= 0) {
    if (siblings.empty()) {
      return ok("smt", "SMT on, cpu " + std::to_string(box.in.cpu) + " has no sibling thread");
    }
    const bool all_isolated = std::all_of(siblings.begin(), siblings.end(),
                                          [&](int s) { return contains(box.isolated, s); });
    if (all_isolated) {
      return ok("smt", "SMT on; the sibling of cpu " + std::to_string(box.in.cpu) + " (" +
                           formatCpuList(siblings) + ") is isolated too, keep it idle");
    }
    return warn("smt",
                "SMT on: cpu " + std::to_string(box.in.cpu) + " shares its core with cpu " +
                    formatCpuList(siblings) + ", whose load slows the RT thread",
                "boot with nosmt (or turn Hyper-Threading off in the BIOS), or add " +
                    formatCpuList(siblings) + " to isolcpus= and keep it idle");
  }
  return warn("smt", "SMT on and the RT thread is not pinned: it may share a core with any load",
              "boot with nosmt, or pin the RT thread (cpu: N) and isolate N and its sibling");
}

CheckLine checkCStates(const Box& box) {
  namespace fs = std::filesystem;
  std::vector<std::string> deep;
  for (const int cpu : checkedCpus(box)) {
    std::error_code ec;
    const fs::path dir = underRoot(box.in.root, cpuPath(cpu, "cpuidle"));
    std::vector<std::string> states;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      if (e.path().filename().string().rfind("state", 0) == 0) {
        states.push_back(e.path().filename().string());
      }
    }
    std::sort(states.begin(), states.end());
    for (const std::string& s : states) {
      const std::string base = cpuPath(cpu, "cpuidle/" + s + "/");
      const std::string name = readLine(box.in.root, base + "name").value_or(s);
      const long latency =
          parseLong(readLine(box.in.root, base + "latency").value_or("0")).value_or(0);
      const bool disabled = readLine(box.in.root, base + "disable").value_or("0") == "1";
      const std::string entry = name + " " + std::to_string(latency) + " us";
      if (latency > 0 && !disabled && std::find(deep.begin(), deep.end(), entry) == deep.end()) {
        deep.push_back(entry);
      }
    }
  }
  if (deep.empty()) {
    return ok("cstates", "no enabled idle state with an exit latency");
  }
  std::string list;
  for (const std::string& d : deep) {
    list += (list.empty() ? "" : ", ") + d;
  }
  if (box.dma_writable) {
    return ok("cstates", "idle states " + list +
                             " are held off while skillsynth-rt holds /dev/cpu_dma_latency at 0");
  }
  return warn("cstates",
              "idle states " + list +
                  " are enabled and /dev/cpu_dma_latency is not writable "
                  "for the service user: each wake-up pays their exit latency",
              "grant /dev/cpu_dma_latency (see its line), or boot with intel_idle.max_cstate=0 "
              "processor.max_cstate=1 (x86) / cpuidle.off=1");
}

CheckLine checkDmaLatency(const Box& box) {
  const FileAccess a = accessFor(box.in.root, "/dev/cpu_dma_latency", *box.user);
  if (!a.exists) {
    return fail("cpu_dma_latency", "no /dev/cpu_dma_latency (kernel without PM QoS?)",
                "use a kernel with CONFIG_CPU_IDLE / PM QoS (Debian's " +
                    std::string(rtKernelPackage()) + " has it)");
  }
  if (a.writable) {
    return ok("cpu_dma_latency", "writable for " + box.user->name + " (" + a.describe + ")");
  }
  return fail("cpu_dma_latency",
              "not writable for " + box.user->name + " (" + a.describe +
                  "); skillsynth-rt refuses to run without holding it at 0",
              "install the package's udev rule (KERNEL==\"cpu_dma_latency\", GROUP=\"skillsynth\", "
              "MODE=\"0660\") and run udevadm trigger, or reboot");
}

CheckLine checkRtprio(const Box& box) {
  const std::string need = std::to_string(box.in.rt_priority);
  if (box.user->uid == 0) {
    return ok("rtprio", "service user is root (CAP_SYS_NICE)");
  }
  const auto pam = pamLimitFor(box.in.root, *box.user, "rtprio");
  const std::string by_hand =
      pam ? "; by hand: rtprio " + pam->value + " (" + pam->where + ")" : "; by hand: none";
  if (box.unit && box.unit->limit_rtprio) {
    const auto value = parseLong(*box.unit->limit_rtprio);
    if (value && *value >= box.in.rt_priority) {
      return ok("rtprio", "LimitRTPRIO=" + *box.unit->limit_rtprio + " >= rt_priority " + need +
                              " (" + box.unit->path + ")" + by_hand);
    }
    return fail("rtprio",
                "LimitRTPRIO=" + *box.unit->limit_rtprio + " < rt_priority " + need + " (" +
                    box.unit->path + "): SCHED_FIFO is refused",
                "LimitRTPRIO=" + need + " or more (systemctl edit " + box.in.unit_name + ")");
  }
  if (pam) {
    const auto value = parseLong(pam->value);
    if (isUnlimited(pam->value) || (value && *value >= box.in.rt_priority)) {
      return ok("rtprio", "rtprio " + pam->value + " >= rt_priority " + need + " (" + pam->where +
                              "; no LimitRTPRIO in a unit)");
    }
  }
  return fail("rtprio",
              "no RT priority limit >= " + need + " for " + box.user->name +
                  (box.unit ? " (no LimitRTPRIO= in " + box.unit->path + ")" : " (no unit)") +
                  by_hand + ": SCHED_FIFO is refused",
              "LimitRTPRIO=" + need + " in " + box.in.unit_name + " (the package's unit has 95)");
}

CheckLine checkMemlock(const Box& box) {
  if (box.user->uid == 0) {
    return ok("memlock", "service user is root (CAP_IPC_LOCK)");
  }
  const auto pam = pamLimitFor(box.in.root, *box.user, "memlock");
  const std::string by_hand =
      pam ? "; by hand: memlock " + pam->value + " (" + pam->where + ")" : "; by hand: none";
  if (box.unit && box.unit->limit_memlock) {
    if (isUnlimited(*box.unit->limit_memlock)) {
      return ok("memlock",
                "LimitMEMLOCK=" + *box.unit->limit_memlock + " (" + box.unit->path + ")" + by_hand);
    }
    return fail("memlock",
                "LimitMEMLOCK=" + *box.unit->limit_memlock + " (" + box.unit->path +
                    "): mlockall(MCL_FUTURE) of the whole process fails once it is reached",
                "LimitMEMLOCK=infinity (systemctl edit " + box.in.unit_name + ")");
  }
  if (pam && isUnlimited(pam->value)) {
    return ok("memlock",
              "memlock " + pam->value + " (" + pam->where + "; no LimitMEMLOCK in a unit)");
  }
  return fail("memlock",
              "no unlimited memlock for " + box.user->name +
                  (box.unit ? " (no LimitMEMLOCK= in " + box.unit->path + ")" : " (no unit)") +
                  by_hand + ": mlockall is refused",
              "LimitMEMLOCK=infinity in " + box.in.unit_name + " (the package's unit has it)");
}

CheckLine checkCan(const Box& box, const CanInterfaceExpectation& e, const IpLinkQuery& ip_link) {
  const std::string name = "can:" + e.interface;
  const std::string sys = "/sys/class/net/" + e.interface + "/";
  const std::string set_up =
      "ip link set " + e.interface + " up type can bitrate " + formatBitrate(e.bitrate_bit_s) +
      (e.data_bitrate_bit_s > 0 ? " dbitrate " + formatBitrate(e.data_bitrate_bit_s) + " fd on"
                                : "");
  const auto flags = readLine(box.in.root, sys + "flags");
  if (!flags) {
    return fail(name, "no interface " + e.interface + " (bus " + e.bus + ")",
                "load the CAN adapter's driver (ip link lists its interface) or name the right "
                "interface in the description's can: buses");
  }
  const std::string type = readLine(box.in.root, sys + "type").value_or("?");
  if (type != "280") {  // ARPHRD_CAN, include/uapi/linux/if_arp.h
    return fail(name, e.interface + " is not a CAN interface (type " + type + ")",
                "name the CAN interface in the description's can: buses");
  }
  std::uint64_t bits = 0;  // "0x1003": the interface flags of include/uapi/linux/if.h
  try {
    bits = std::stoull(*flags, nullptr, 0);
  } catch (const std::exception&) {
    bits = 0;
  }
  if ((bits & 0x1U) == 0) {  // IFF_UP
    return fail(name, e.interface + " is down (bus " + e.bus + ")", set_up);
  }
  if (!ip_link) {
    return ok(name, e.interface + " up (bit rate not checked)");
  }
  const IpLinkRun run = ip_link(e.interface);
  if (!run.ok) {
    return warn(name, e.interface + " up; bit rate not checked: " + run.error,
                "install iproute2 (ip -details link show " + e.interface + ")");
  }
  std::string error;
  const auto details = parseIpLinkJson(run.output, error);
  if (!details) {
    return warn(name, e.interface + " up; bit rate not checked: " + error, {});
  }
  if (details->kind == "vcan") {
    return warn(name, e.interface + " is a virtual CAN interface (vcan): no bus, no bit rate",
                "for the robot, name its real CAN interface in the description");
  }
  if (!details->bitrate_bit_s) {
    return warn(name, e.interface + " up (" + details->kind + "), its bit rate is not reported",
                "ip -details link show " + e.interface);
  }
  if (*details->bitrate_bit_s != e.bitrate_bit_s) {
    return fail(name,
                e.interface + " runs at " + formatBitrate(*details->bitrate_bit_s) +
                    " bit/s, bus " + e.bus + " is described at " + formatBitrate(e.bitrate_bit_s),
                "ip link set " + e.interface + " down; " + set_up);
  }
  if (e.data_bitrate_bit_s > 0 && details->data_bitrate_bit_s.value_or(0) != e.data_bitrate_bit_s) {
    return fail(name,
                e.interface + " data phase at " +
                    formatBitrate(details->data_bitrate_bit_s.value_or(0)) +
                    " bit/s, described at " + formatBitrate(e.data_bitrate_bit_s),
                "ip link set " + e.interface + " down; " + set_up);
  }
  const std::string rate = formatBitrate(*details->bitrate_bit_s) + " bit/s";
  if (details->state == "BUS-OFF") {
    return fail(name, e.interface + " at " + rate + " is BUS-OFF",
                "check cabling and termination (120 ohm at each end), then ip link set " +
                    e.interface + " type can restart");
  }
  if (details->state == "ERROR-PASSIVE" || details->state == "ERROR-WARNING") {
    return warn(name, e.interface + " at " + rate + " is " + details->state,
                "check cabling, termination and that every node runs at " + rate);
  }
  return ok(name,
            e.interface + " up at " + rate + (details->state.empty() ? "" : ", " + details->state));
}

CheckLine checkComedi(const Box& box, const ComediDeviceExpectation& d) {
  const std::string name = "comedi:" + d.name;
  struct UserAccount nobody;
  const UserAccount& user = box.user ? *box.user : nobody;
  const FileAccess a = accessFor(box.in.root, d.path, user);
  if (!a.exists) {
    return fail(name, "no " + d.path + " (device " + d.name + ")",
                "load the board's comedi driver and attach it (comedi_config " + d.path +
                    " <driver>), see drivers/daq/README.md");
  }
  if (!box.user) {
    return ok(name, d.path + " exists (" + a.describe + ")");
  }
  if (!a.readable || !a.writable) {
    return fail(name, user.name + " cannot open " + d.path + " read-write (" + a.describe + ")",
                "add " + user.name + " to the device's group (usermod -aG <group> " + user.name +
                    ") or grant it with a udev rule");
  }
  return ok(name, d.path + " read-write for " + user.name + " (" + a.describe + ")");
}

}  // namespace

std::string_view toString(CheckStatus status) noexcept {
  switch (status) {
    case CheckStatus::kOk:
      return "OK";
    case CheckStatus::kWarn:
      return "WARN";
    case CheckStatus::kFail:
      return "FAIL";
  }
  return "?";
}

bool BoxCheckResult::anyFail() const noexcept {
  return count(CheckStatus::kFail) > 0;
}

int BoxCheckResult::count(CheckStatus status) const noexcept {
  return static_cast<int>(std::count_if(lines.begin(), lines.end(),
                                        [&](const CheckLine& l) { return l.status == status; }));
}

std::string_view rtKernelPackage() noexcept {
#if defined(__aarch64__)
  return "linux-image-rt-arm64";
#else
  return "linux-image-rt-amd64";
#endif
}

BoxCheckResult checkBox(const BoxCheckInput& input, const IpLinkQuery& ip_link) {
  Box box{input, {}, {}, {}, {}, {}, false};
  box.cmdline = parseKernelCmdline(readText(input.root, "/proc/cmdline").value_or(""));
  box.online = parseCpuList(readLine(input.root, "/sys/devices/system/cpu/online").value_or(""))
                   .value_or(std::vector<int>{});
  if (const auto it = box.cmdline.find("isolcpus"); it != box.cmdline.end()) {
    box.isolated = parseIsolcpus(it->second).value_or(std::vector<int>{});
  }
  box.unit = readServiceUnit(input.root, input.unit_name);

  BoxCheckResult result;
  result.service_user = !input.service_user.empty()  ? input.service_user
                        : box.unit && box.unit->user ? *box.unit->user
                                                     : std::string("skillsynth");
  box.user = lookUpUser(input.root, result.service_user);
  if (box.user) {
    box.dma_writable = accessFor(input.root, "/dev/cpu_dma_latency", *box.user).writable;
  }

  std::vector<CheckLine>& lines = result.lines;
  lines.push_back(checkRtKernel(box));
  lines.push_back(checkCpu(box));
  if (input.cpu >= 0) {
    lines.push_back(checkBootParameter(box, "isolcpus",
                                       "is not isolated: the scheduler puts other tasks on it"));
    lines.push_back(checkBootParameter(box, "nohz_full",
                                       "keeps its scheduler tick: a timer interrupt every 1-4 ms"));
    lines.push_back(
        checkBootParameter(box, "rcu_nocbs", "runs RCU callbacks: softirq work between cycles"));
  }
  lines.push_back(checkGovernor(box));
  lines.push_back(checkSmt(box));
  lines.push_back(checkCStates(box));
  if (box.unit) {
    lines.push_back(
        ok("service_unit", box.unit->path + " (User=" + box.unit->user.value_or("root") + ")"));
  } else {
    lines.push_back(warn("service_unit", "no " + input.unit_name + " installed",
                         "install the skillsynth-rt package (apt install ./skillsynth-rt_*.deb)"));
  }
  if (box.user) {
    lines.push_back(
        ok("service_user", result.service_user + " (uid " + std::to_string(box.user->uid) + ")"));
    lines.push_back(checkDmaLatency(box));
    lines.push_back(checkRtprio(box));
    lines.push_back(checkMemlock(box));
  } else {
    lines.push_back(
        fail("service_user",
             "no user " + result.service_user + ": cpu_dma_latency, rtprio and memlock not checked",
             "install the skillsynth-rt package (its postinst creates the user), or "
             "pass --service-user"));
  }
  for (const CanInterfaceExpectation& e : input.can) {
    lines.push_back(checkCan(box, e, ip_link));
  }
  for (const ComediDeviceExpectation& d : input.comedi) {
    lines.push_back(checkComedi(box, d));
  }
  return result;
}

}  // namespace skillsynth::rt::boxcheck
