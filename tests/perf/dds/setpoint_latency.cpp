// setpoint_latency: measures the setpoint path of a running skillsynth-rt
// (--source dds) on this machine. It publishes JointSetpoint samples at
// --rate (mid-range positions, a tiny wiggle), collects the JointState stream
// and, per applied setpoint, takes
//   apply:     StateSample.setpoint_applied_ns  - sample stamp (host publish -> RT apply)
//   transport: JointState.setpoint_received_ns  - sample stamp (host publish -> comms-thread take)
// Both stamps are CLOCK_MONOTONIC of this machine. The apply figure includes
// the wait for the next 2 ms cycle (uniform in [0, period) for an
// unsynchronised stream); the transport figure is the DDS part alone.
// Measured, never asserted: scripts/setpoint-latency runs it beside ddsperf.
//
// Usage: see --help.

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "skillsynth/host/dds/controller_client.hpp"
#include "skillsynth/host/dds/endpoints.hpp"
#include "skillsynth/host/dds/state_stats.hpp"
#include "skillsynth/host/dds/status_text.hpp"

namespace dds = skillsynth::host::dds;

namespace {

struct Options {
  std::uint32_t domain = 0;
  std::size_t count = 10000;
  double rate_hz = 500.0;
  double timeout_s = 120.0;
  bool json = false;
  std::string security;
};

constexpr const char* kUsage =
    "usage: setpoint_latency --domain N [--count N] [--rate HZ] [--timeout S] [--security DIR]\n"
    "                        [--json]\n"
    "Publishes JointSetpoint samples to a running skillsynth-rt (--source dds) on this\n"
    "machine and prints, per applied setpoint, host publish -> RT apply and host\n"
    "publish -> the controller's take (p50/p99/max, us), and how long dds_write took.\n"
    "scripts/setpoint-latency runs it beside ddsperf; docs/latency.md.\n"
    "  --domain N      the controller's DDS domain id (required)\n"
    "  --count N       applied setpoints to measure (default 10000)\n"
    "  --rate HZ       publish rate (default 500)\n"
    "  --timeout S     give up after S seconds (default 120)\n"
    "  --security DIR  this host's DDS Security folder (toolchain/security/make-pki)\n"
    "  --json          also print every figure as one JSON line on stdout\n";

int usage(const char* argv0) {
  std::fprintf(stderr, "%s: bad arguments\n%s", argv0, kUsage);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    if (a == "-h" || a == "--help") {
      std::printf("%s", kUsage);
      return 0;
    }
    if (a == "--json") {
      o.json = true;
    } else if (a == "--domain" && (v = next()) != nullptr) {
      o.domain = static_cast<std::uint32_t>(std::strtoul(v, nullptr, 10));
    } else if (a == "--count" && (v = next()) != nullptr) {
      o.count = std::strtoul(v, nullptr, 10);
    } else if (a == "--rate" && (v = next()) != nullptr) {
      o.rate_hz = std::strtod(v, nullptr);
    } else if (a == "--security" && (v = next()) != nullptr) {
      o.security = v;
    } else if (a == "--timeout" && (v = next()) != nullptr) {
      o.timeout_s = std::strtod(v, nullptr);
    } else {
      return usage(argv[0]);
    }
  }
  if (o.rate_hz <= 0.0 || o.count == 0) {
    return usage(argv[0]);
  }

  const dds::Domain domain(o.domain, o.security);
  dds::Reader<dds::Status> status_reader(domain);
  dds::Reader<dds::State> state_reader(domain);
  dds::Writer<dds::Setpoint> writer(domain);
  const auto status = dds::waitForStatus(status_reader, "", std::chrono::seconds(10));
  if (!status) {
    std::fprintf(stderr, "setpoint_latency: no controller on domain %u\n", o.domain);
    return 1;
  }
  if (!writer.waitForReaders(1, std::chrono::seconds(10))) {
    std::fprintf(stderr, "setpoint_latency: the controller's setpoint reader never matched\n");
    return 1;
  }
  // The controller's limits are not on the wire; its current reference is a
  // valid position, so wiggle 1 mrad about the measured state.
  dds::State first{};
  {
    std::vector<dds::State> got;
    const auto end = dds::monotonicNs() + 5'000'000'000;
    while (got.empty() && dds::monotonicNs() < end) {
      (void)state_reader.wait(std::chrono::milliseconds(50));
      state_reader.takeAll(got);
    }
    if (got.empty()) {
      std::fprintf(stderr, "setpoint_latency: no JointState from the controller\n");
      return 1;
    }
    first = got.back();
  }

  std::atomic<bool> stop{false};
  // How long dds_write takes on this host (serialise, key hash, send on
  // loopback): part of both our figure and ddsperf's one-way.
  std::vector<std::int64_t> write_ns;
  write_ns.reserve(o.count * 4);
  std::thread publisher([&] {
    dds::Setpoint sp{};
    sp.mode = skillsynth_proto_SETPOINT_MODE_POSITION;
    sp.joint_count = status->joint_count;
    auto seq = static_cast<std::uint64_t>(dds::monotonicNs() / 1000);
    const auto period_ns = static_cast<std::int64_t>(1e9 / o.rate_hz);
    std::int64_t next = dds::monotonicNs();
    for (std::uint64_t k = 0; !stop.load(); ++k) {
      for (std::uint32_t j = 0; j < sp.joint_count; ++j) {
        sp.position_rad[j] = first.position_rad[j] + 1e-3 * std::sin(static_cast<double>(k) * 0.01);
      }
      sp.sequence_number = ++seq;
      sp.stamp_ns = dds::monotonicNs();
      writer.write(sp);
      if (write_ns.size() < write_ns.capacity()) {
        write_ns.push_back(dds::monotonicNs() - sp.stamp_ns);
      }
      next += period_ns;
      std::this_thread::sleep_until(
          std::chrono::steady_clock::time_point(std::chrono::nanoseconds(next)));
    }
  });

  dds::StateStats stats;
  std::vector<dds::State> batch;
  const std::int64_t give_up = dds::monotonicNs() + static_cast<std::int64_t>(o.timeout_s * 1e9);
  const std::int64_t start_ns = dds::monotonicNs();
  std::int64_t last_progress = start_ns;
  while (stats.applyLatency().count < o.count && dds::monotonicNs() < give_up) {
    (void)state_reader.wait(std::chrono::milliseconds(50));
    batch.clear();
    state_reader.takeAll(batch);
    for (const auto& s : batch) {
      // Only setpoints this run published (stamped after start) count.
      if (s.setpoint_stamp_ns >= start_ns) {
        stats.add(s);
      }
    }
    if (dds::monotonicNs() - last_progress > 1'000'000'000) {
      last_progress = dds::monotonicNs();
      std::fprintf(stderr, "\rsetpoint_latency: %zu / %zu applied setpoints",
                   stats.applyLatency().count, o.count);
    }
  }
  stop.store(true);
  publisher.join();
  std::fprintf(stderr, "\n");
  const auto apply = stats.applyLatency();
  const auto transport = stats.transportLatency();
  const auto write = dds::latencyFigures(write_ns);
  const auto final_status = dds::waitForStatus(status_reader, "", std::chrono::seconds(2));
  if (o.json) {
    nlohmann::json j{{"domain", o.domain},
                     {"rate_hz", o.rate_hz},
                     {"period_s", static_cast<double>(status->period_ns) * 1e-9},
                     {"apply", dds::toJson(apply)},
                     {"transport", dds::toJson(transport)},
                     {"host_write", dds::toJson(write)},
                     {"state_samples", stats.samples()},
                     {"state_cycle_gaps", stats.cycleGaps()}};
    if (final_status) {
      j["rejected"] = final_status->setpoints_rejected;
      j["overruns"] = final_status->overruns;
    }
    std::cout << j.dump() << "\n";
  }
  std::fprintf(stderr,
               "setpoint path over %zu applied setpoints (%.0f Hz stream, %.1f ms cycle):\n"
               "  host publish -> RT apply        p50 %8.1f us  p99 %8.1f us  max %8.1f us\n"
               "  host publish -> comms receive   p50 %8.1f us  p99 %8.1f us  max %8.1f us  (%zu)\n"
               "  host dds_write alone            p50 %8.1f us  p99 %8.1f us  max %8.1f us\n",
               apply.count, o.rate_hz, static_cast<double>(status->period_ns) * 1e-6, apply.p50_us,
               apply.p99_us, apply.max_us, transport.p50_us, transport.p99_us, transport.max_us,
               transport.count, write.p50_us, write.p99_us, write.max_us);
  return apply.count >= o.count ? 0 : 1;
}
