// `skillsynth monitor`: the controller's status and joint state live, as a
// compact table refreshed in place on stderr; or (--csv) the state stream
// recorded to a CSV file. --duration bounds the run; --json prints a summary
// (tracking error, setpoint latency) at the end.

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "domain_options.hpp"
#include "skillsynth/host/dds/controller_client.hpp"
#include "skillsynth/host/dds/interrupt.hpp"
#include "skillsynth/host/dds/state_stats.hpp"
#include "skillsynth/host/dds/status_text.hpp"
#include "skillsynth/host/streaming_file.hpp"

namespace skillsynth::cli {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

struct MonitorOptions {
  std::uint32_t domain = 0;
  std::string security;
  std::string robot;
  std::string csv;
  double duration_s = 0.0;  // 0: until Ctrl-C
  double refresh_hz = 5.0;
  bool json = false;
};

std::string jointLabel(const std::vector<std::string>& names, std::uint32_t j) {
  return j < names.size() ? names[j] : "j" + std::to_string(j);
}

/// The table: one status line, then one line per joint. Returns its line count.
int printTable(const std::optional<host::dds::Status>& status,
               const std::optional<host::dds::State>& state, const std::vector<std::string>& names,
               int previous_lines) {
  std::ostringstream o;
  char line[256];
  if (status) {
    std::snprintf(line, sizeof line,
                  "%-12s %-8s cycles %-9llu overruns %-5llu rejected %-5llu age %s\033[K\n",
                  host::dds::robotIdOf(status->robot_id).c_str(), status->safety_state_text,
                  static_cast<unsigned long long>(status->cycles),
                  static_cast<unsigned long long>(status->overruns),
                  static_cast<unsigned long long>(status->setpoints_rejected),
                  status->setpoint_age_ns < 0
                      ? "-"
                      : (std::to_string(status->setpoint_age_ns / 1'000'000) + " ms").c_str());
  } else {
    std::snprintf(line, sizeof line, "(no status yet)\033[K\n");
  }
  o << line;
  int lines = 1;
  if (state) {
    o << "joint              pos_deg   ref_deg   err_deg     cmd_a     cur_a\033[K\n";
    ++lines;
    const std::uint32_t n =
        std::min<std::uint32_t>(state->joint_count, skillsynth_proto_MAX_JOINTS);
    for (std::uint32_t j = 0; j < n; ++j) {
      std::snprintf(line, sizeof line, "%-16s %9.2f %9.2f %9.3f %9.3f %9.3f\033[K\n",
                    jointLabel(names, j).c_str(), state->position_rad[j] * kDegPerRad,
                    state->reference_rad[j] * kDegPerRad,
                    (state->reference_rad[j] - state->position_rad[j]) * kDegPerRad,
                    state->command_a[j], state->current_a[j]);
      o << line;
      ++lines;
    }
  }
  if (previous_lines > 0) {
    std::fprintf(stderr, "\033[%dA", previous_lines);  // back to the table's first line
  }
  std::fputs(o.str().c_str(), stderr);
  std::fflush(stderr);
  return lines;
}

int runMonitor(const MonitorOptions& o) {
  host::dds::installInterruptHandler();
  const host::dds::Domain domain(o.domain, o.security);
  host::dds::Reader<host::dds::Status> status_reader(domain);
  host::dds::Reader<host::dds::State> state_reader(domain);
  const bool tty = isatty(STDERR_FILENO) != 0;
  const bool show_table = o.csv.empty() && !o.json;

  std::optional<host::dds::Status> status;
  std::optional<host::dds::State> state;
  std::vector<std::string> names;
  host::dds::StateStats stats;
  // --csv goes to disk as it comes (bounded memory): <file>.part, flushed at
  // 64 KiB and every half second, renamed to <file> at the end.
  std::optional<host::StreamingFile> csv_file;
  if (!o.csv.empty()) {
    csv_file.emplace(o.csv);
  }
  std::int64_t next_flush_ns = 0;
  std::ostringstream csv;
  bool csv_header = false;
  std::int64_t first_stamp_ns = 0;
  std::size_t csv_rows = 0;

  // The status names the joints (CSV header, table); it is transient-local,
  // so a running controller answers at once.
  status = host::dds::waitForStatus(status_reader, o.robot, std::chrono::seconds(2));
  if (status) {
    names = host::dds::jointNamesOf(*status);
  }
  const std::int64_t start_ns = host::dds::monotonicNs();
  const auto refresh_ns = static_cast<std::int64_t>(1e9 / o.refresh_hz);
  std::int64_t next_refresh_ns = start_ns;
  int table_lines = 0;
  std::vector<host::dds::State> states;
  std::vector<host::dds::Status> statuses;
  while (!host::dds::interrupted()) {
    const std::int64_t now_ns = host::dds::monotonicNs();
    if (o.duration_s > 0.0 && now_ns - start_ns >= static_cast<std::int64_t>(o.duration_s * 1e9)) {
      break;
    }
    (void)state_reader.wait(std::chrono::milliseconds(20));
    statuses.clear();
    status_reader.takeAll(statuses);
    for (const auto& s : statuses) {
      if (o.robot.empty() || host::dds::robotIdOf(s.robot_id) == o.robot) {
        status = s;
        names = host::dds::jointNamesOf(s);
      }
    }
    states.clear();
    state_reader.takeAll(states);
    for (const auto& s : states) {
      if (!o.robot.empty() && host::dds::robotIdOf(s.robot_id) != o.robot) {
        continue;
      }
      stats.add(s);
      state = s;
      if (!o.csv.empty()) {
        const std::uint32_t n = std::min<std::uint32_t>(s.joint_count, skillsynth_proto_MAX_JOINTS);
        if (!csv_header) {
          csv << "# skillsynth monitor: JointState stream (SI units)\n";
          csv << "t,cycle,state";
          for (const char* field : {"pos_rad", "ref_rad", "cmd_a", "cur_a"}) {
            for (std::uint32_t j = 0; j < n; ++j) {
              csv << "," << jointLabel(names, j) << "_" << field;
            }
          }
          csv << "\n";
          csv_header = true;
          csv_file->append(csv.str());
          csv.str(std::string());
          first_stamp_ns = s.stamp_ns;
        }
        csv.precision(9);
        csv << static_cast<double>(s.stamp_ns - first_stamp_ns) * 1e-9 << "," << s.cycle << ","
            << static_cast<int>(s.safety_state);
        csv.precision(17);
        for (const double* a : {s.position_rad, s.reference_rad, s.command_a, s.current_a}) {
          for (std::uint32_t j = 0; j < n; ++j) {
            csv << "," << a[j];
          }
        }
        csv << "\n";
        ++csv_rows;
        csv_file->append(csv.str());
        csv.str(std::string());
      }
    }
    if (csv_file && now_ns >= next_flush_ns) {
      csv_file->flush();
      next_flush_ns = now_ns + 500'000'000;
    }
    if (show_table && now_ns >= next_refresh_ns) {
      next_refresh_ns = now_ns + refresh_ns;
      table_lines = printTable(status, state, names, tty ? table_lines : 0);
    }
  }
  if (!o.csv.empty()) {
    csv_file->finish();
    std::cerr << "skillsynth monitor: " << csv_rows << " state samples -> " << o.csv << "\n";
  }
  if (o.json) {
    nlohmann::json j = stats.toJson();
    j["status"] = status ? host::dds::statusToJson(*status) : nlohmann::json(nullptr);
    std::cout << j.dump() << "\n";
  }
  if (!status && stats.samples() == 0) {
    std::cerr << "skillsynth monitor: nothing received on domain " << o.domain << "\n";
    return kExitFailed;
  }
  return kExitOk;
}

const CommandRegistration kRegistration{
    "monitor", "show the controller's status and joint state live, or record state to CSV",
    [](CLI::App& sub) {
      auto o = std::make_shared<MonitorOptions>();
      sub.add_option("--csv", o->csv, "record the state stream to this CSV instead of showing it");
      sub.add_option("--duration", o->duration_s, "stop after this many seconds (default: Ctrl-C)")
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--refresh", o->refresh_hz, "table refreshes per second")
          ->capture_default_str()
          ->check(CLI::PositiveNumber);
      addDomainOptions(sub, o->domain, o->security);
      addRobotOption(sub, o->robot);
      sub.add_flag("--json", o->json,
                   "print a JSON summary (status, tracking error, setpoint latency) at the end");
      return [o] { return runMonitor(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
