// `skillsynth record FILE.csv --duration S`: the joint angles the setpoint
// stream asked the controller for (the desired angles, what a motor tape is:
// an operator's kick stays a kick even where the RT side's reference limiter
// executed it as a bounded move), or with --signal the limited reference in
// force or the measured positions, as a recording CSV (DESIGN.md format, `_rad`
// columns named after the controller's actuators) that `prepare` and `play`
// accept. Times are the controller's cycle times (cycle count x period), and
// with --rate the samples lie on the exact grid k / rate (issue 9).

#include <chrono>
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "domain_options.hpp"
#include "record_clock.hpp"
#include "record_output.hpp"
#include "skillsynth/host/dds/controller_client.hpp"
#include "skillsynth/host/dds/interrupt.hpp"
#include "skillsynth/host/dds/status_text.hpp"
#include "skillsynth/host/grid_resampler.hpp"
#include "skillsynth/host/recording.hpp"

namespace skillsynth::cli {
namespace {

struct RecordOptions {
  std::string file;
  double duration_s = 0.0;
  double rate_hz = 0.0;  // 0: every state sample received
  double wait_s = 3.0;
  std::uint32_t domain = 0;
  std::string security;
  std::string robot;
  std::string signal = "setpoint";  // setpoint | reference | measured
  bool json = false;
};

/// The controller recorded from: its status (robot, period) and its joints.
struct RecordSource {
  host::dds::Status status;
  std::vector<std::string> names;
};

/// The controller's status within --wait; nullopt, after saying why, when
/// none answered or it announced no joints.
std::optional<RecordSource> waitForController(host::dds::Reader<host::dds::Status>& reader,
                                              const RecordOptions& o) {
  const auto status = host::dds::waitForStatus(reader, o.robot,
                                               std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                   std::chrono::duration<double>(o.wait_s)));
  if (!status) {
    std::cerr << "skillsynth record: no controller answered on domain " << o.domain << " within "
              << o.wait_s << " s\n";
    return std::nullopt;
  }
  RecordSource source{*status, host::dds::jointNamesOf(*status)};
  if (source.names.empty()) {
    std::cerr << "skillsynth record: the controller announced no joints\n";
    return std::nullopt;
  }
  return source;
}

/// --duration of the robot's state stream, --signal's field of each sample,
/// onto `grid`; gives up --wait after the duration when the stream stops.
void sampleStates(host::dds::Reader<host::dds::State>& reader, const RecordOptions& o,
                  const RecordSource& source, host::GridResampler& grid) {
  const host::dds::Status& status = source.status;
  const std::size_t joints = source.names.size();
  RecordClock clock(status.period_ns > 0 ? static_cast<double>(status.period_ns) * 1e-9 : 0.0);
  const auto duration_ns = static_cast<std::int64_t>(o.duration_s * 1e9);
  // Wall bound: the stream may never start (controller stopped).
  const std::int64_t give_up_ns =
      host::dds::monotonicNs() + duration_ns + static_cast<std::int64_t>(o.wait_s * 1e9);
  // The recorded field of each state sample, chosen once.
  using Field = decltype(&host::dds::State::setpoint_rad);
  const Field signal = o.signal == "measured"    ? &host::dds::State::position_rad
                       : o.signal == "reference" ? &host::dds::State::reference_rad
                                                 : &host::dds::State::setpoint_rad;
  std::vector<host::dds::State> batch;
  std::vector<double> row(joints);
  bool done = false;
  while (!done && !host::dds::interrupted() && host::dds::monotonicNs() < give_up_ns) {
    (void)reader.wait(std::chrono::milliseconds(20));
    batch.clear();
    reader.takeAll(batch);
    for (const auto& s : batch) {
      if ((!o.robot.empty() && host::dds::robotIdOf(s.robot_id) != o.robot) ||
          s.joint_count != joints) {
        continue;
      }
      const std::optional<double> t = clock.timeOf(s.cycle, s.stamp_ns);
      if (!t) {
        continue;
      }
      if (*t > o.duration_s + 1e-9) {
        done = true;
        break;
      }
      const double* q = s.*signal;
      row.assign(q, q + joints);
      grid.add(*t, row);
    }
  }
}

int runRecord(const RecordOptions& o) {
  host::dds::installInterruptHandler();
  const host::dds::Domain domain(o.domain, o.security);
  host::dds::Reader<host::dds::Status> status_reader(domain);
  host::dds::Reader<host::dds::State> state_reader(domain);
  const std::optional<RecordSource> source = waitForController(status_reader, o);
  if (!source) {
    return kExitFailed;
  }
  // A setpoint holds until the next (a kick stays one step); the reference
  // and the measured angle move between cycles.
  host::GridResampler grid(o.rate_hz, o.signal == "setpoint"
                                          ? host::GridResampler::Between::kHold
                                          : host::GridResampler::Between::kInterpolate);
  sampleStates(state_reader, o, *source, grid);
  const std::vector<double>& t_s = grid.times();
  if (t_s.empty()) {
    std::cerr << "skillsynth record: no joint state received\n";
    return kExitFailed;
  }
  host::writeRecording(
      o.file, recordingOf(source->names, t_s, grid.rows(),
                          recordComment(host::dds::robotIdOf(source->status.robot_id), o.signal,
                                        o.rate_hz)));
  std::cerr << "skillsynth record: " << t_s.size() << " samples, " << t_s.back() << " s -> "
            << o.file << "\n";
  if (o.json) {
    std::cout << nlohmann::json{{"file", o.file},
                                {"samples", t_s.size()},
                                {"duration_s", t_s.back()},
                                {"signal", o.signal},
                                {"joints", source->names}}
                     .dump()
              << "\n";
  }
  return kExitOk;
}

const CommandRegistration kRegistration{
    "record",
    "record the desired joint angles the controller was streamed (or its limited reference, or "
    "the measured angles) as a recording CSV",
    [](CLI::App& sub) {
      auto o = std::make_shared<RecordOptions>();
      sub.add_option("file", o->file, "output recording CSV")->required();
      sub.add_option("--duration", o->duration_s, "seconds of state to record")
          ->required()
          ->check(CLI::PositiveNumber);
      sub.add_option("--rate", o->rate_hz,
                     "samples on the exact grid k / rate: the setpoint in force at each, the "
                     "reference or measured angle interpolated (default: every state sample)")
          ->check(CLI::Range(0.1, 100000.0));
      sub.add_option("--signal", o->signal,
                     "setpoint: the desired angles streamed (a motor tape); reference: after the "
                     "RT side's velocity/acceleration limiter; measured: the encoders (PD lag "
                     "flattens kicks: not a motor tape)")
          ->capture_default_str()
          ->check(CLI::IsMember({"setpoint", "reference", "measured"}));
      sub.add_flag_callback(
          "--measured", [o] { o->signal = "measured"; }, "same as --signal measured");
      sub.add_option("--wait", o->wait_s, "seconds to wait for the controller")
          ->capture_default_str()
          ->check(CLI::NonNegativeNumber);
      addDomainOptions(sub, o->domain, o->security);
      addRobotOption(sub, o->robot);
      sub.add_flag("--json", o->json, "print a JSON summary on stdout");
      return [o] { return runRecord(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
