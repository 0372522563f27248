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
#include "skillsynth/host/dds/state_csv.hpp"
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
                    host::dds::jointLabelOf(names, j).c_str(), state->position_rad[j] * kDegPerRad,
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

/// What the monitor has seen of its robot: the latest status (which names
/// the joints) and state, and the figures over every state.
struct MonitorView {
  std::optional<host::dds::Status> status;
  std::optional<host::dds::State> state;
  std::vector<std::string> names;
  host::dds::StateStats stats;
};

/// --csv: the state stream goes to disk as it comes (bounded memory):
/// <file>.part, flushed at 64 KiB and every half second, renamed to <file>
/// at the end.
class CsvRecording {
 public:
  explicit CsvRecording(const std::string& path) : file_(path) {}

  void add(const host::dds::State& state, const std::vector<std::string>& names) {
    file_.append(csv_.textFor(state, names));
  }

  void flushEveryHalfSecond(std::int64_t now_ns) {
    if (now_ns >= next_flush_ns_) {
      file_.flush();
      next_flush_ns_ = now_ns + 500'000'000;
    }
  }

  void finish() { file_.finish(); }
  [[nodiscard]] std::size_t rows() const noexcept { return csv_.rows(); }

 private:
  host::StreamingFile file_;
  host::dds::StateCsv csv_;
  std::int64_t next_flush_ns_ = 0;
};

/// The statuses that arrived: the robot's latest (any robot's without
/// --robot) becomes the view's, and names its joints.
void takeStatuses(host::dds::Reader<host::dds::Status>& reader, const std::string& robot,
                  std::vector<host::dds::Status>& statuses, MonitorView& view) {
  statuses.clear();
  reader.takeAll(statuses);
  for (const auto& s : statuses) {
    if (robot.empty() || host::dds::robotIdOf(s.robot_id) == robot) {
      view.status = s;
      view.names = host::dds::jointNamesOf(s);
    }
  }
}

/// The states that arrived from the robot: each counted, the latest shown,
/// each recorded under --csv.
void takeStates(host::dds::Reader<host::dds::State>& reader, const std::string& robot,
                std::vector<host::dds::State>& states, MonitorView& view, CsvRecording* csv) {
  states.clear();
  reader.takeAll(states);
  for (const auto& s : states) {
    if (!robot.empty() && host::dds::robotIdOf(s.robot_id) != robot) {
      continue;
    }
    view.stats.add(s);
    view.state = s;
    if (csv != nullptr) {
      csv->add(s, view.names);
    }
  }
}

/// The end of a run: the CSV renamed into place, the --json summary, and
/// exit 1 when nothing at all came from the domain.
int finishMonitor(const MonitorOptions& o, const MonitorView& view,
                  std::optional<CsvRecording>& csv) {
  if (csv) {
    csv->finish();
    std::cerr << "skillsynth monitor: " << csv->rows() << " state samples -> " << o.csv << "\n";
  }
  if (o.json) {
    nlohmann::json j = view.stats.toJson();
    j["status"] = view.status ? host::dds::statusToJson(*view.status) : nlohmann::json(nullptr);
    std::cout << j.dump() << "\n";
  }
  if (!view.status && view.stats.samples() == 0) {
    std::cerr << "skillsynth monitor: nothing received on domain " << o.domain << "\n";
    return kExitFailed;
  }
  return kExitOk;
}

int runMonitor(const MonitorOptions& o) {
  host::dds::installInterruptHandler();
  const host::dds::Domain domain(o.domain, o.security);
  host::dds::Reader<host::dds::Status> status_reader(domain);
  host::dds::Reader<host::dds::State> state_reader(domain);
  const bool tty = isatty(STDERR_FILENO) != 0;
  const bool show_table = o.csv.empty() && !o.json;
  MonitorView view;
  std::optional<CsvRecording> csv;
  if (!o.csv.empty()) {
    csv.emplace(o.csv);
  }
  // The status names the joints (CSV header, table); it is transient-local,
  // so a running controller answers at once.
  view.status = host::dds::waitForStatus(status_reader, o.robot, std::chrono::seconds(2));
  if (view.status) {
    view.names = host::dds::jointNamesOf(*view.status);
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
    takeStatuses(status_reader, o.robot, statuses, view);
    takeStates(state_reader, o.robot, states, view, csv ? &*csv : nullptr);
    if (csv) {
      csv->flushEveryHalfSecond(now_ns);
    }
    if (show_table && now_ns >= next_refresh_ns) {
      next_refresh_ns = now_ns + refresh_ns;
      table_lines = printTable(view.status, view.state, view.names, tty ? table_lines : 0);
    }
  }
  return finishMonitor(o, view, csv);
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
