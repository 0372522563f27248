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
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "domain_options.hpp"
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

int runRecord(const RecordOptions& o) {
  host::dds::installInterruptHandler();
  const host::dds::Domain domain(o.domain, o.security);
  host::dds::Reader<host::dds::Status> status_reader(domain);
  host::dds::Reader<host::dds::State> state_reader(domain);
  const auto status = host::dds::waitForStatus(status_reader, o.robot,
                                               std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                   std::chrono::duration<double>(o.wait_s)));
  if (!status) {
    std::cerr << "skillsynth record: no controller answered on domain " << o.domain << " within "
              << o.wait_s << " s\n";
    return kExitFailed;
  }
  const std::vector<std::string> names = host::dds::jointNamesOf(*status);
  if (names.empty()) {
    std::cerr << "skillsynth record: the controller announced no joints\n";
    return kExitFailed;
  }

  // The control period turns cycle counts into exact times (stamps carry
  // the wake-up jitter of the RT thread).
  const double period_s =
      status->period_ns > 0 ? static_cast<double>(status->period_ns) * 1e-9 : 0.0;
  // A setpoint holds until the next (a kick stays one step); the reference
  // and the measured angle move between cycles.
  host::GridResampler grid(o.rate_hz, o.signal == "setpoint"
                                          ? host::GridResampler::Between::kHold
                                          : host::GridResampler::Between::kInterpolate);
  bool started = false;
  std::uint64_t first_cycle = 0;
  std::int64_t first_ns = 0;
  std::uint64_t last_cycle = 0;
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
  std::vector<double> row(names.size());
  bool done = false;
  while (!done && !host::dds::interrupted() && host::dds::monotonicNs() < give_up_ns) {
    (void)state_reader.wait(std::chrono::milliseconds(20));
    batch.clear();
    state_reader.takeAll(batch);
    for (const auto& s : batch) {
      if ((!o.robot.empty() && host::dds::robotIdOf(s.robot_id) != o.robot) ||
          s.joint_count != names.size() || (started && s.cycle <= last_cycle)) {
        continue;
      }
      if (!started) {
        started = true;
        first_cycle = s.cycle;
        first_ns = s.stamp_ns;
      }
      const double t = period_s > 0.0 ? static_cast<double>(s.cycle - first_cycle) * period_s
                                      : static_cast<double>(s.stamp_ns - first_ns) * 1e-9;
      if (t > o.duration_s + 1e-9) {
        done = true;
        break;
      }
      last_cycle = s.cycle;
      const double* q = s.*signal;
      row.assign(q, q + names.size());
      grid.add(t, row);
    }
  }
  const std::vector<double>& t_s = grid.times();
  const std::vector<std::vector<double>>& rows = grid.rows();
  if (t_s.empty()) {
    std::cerr << "skillsynth record: no joint state received\n";
    return kExitFailed;
  }
  host::Recording rec;
  rec.comments.push_back(
      "recorded by skillsynth record from robot " + host::dds::robotIdOf(status->robot_id) +
      (o.signal == "measured"    ? " (measured positions)"
       : o.signal == "reference" ? " (reference in force, after the RT side's limiter)"
                                 : " (setpoint: the desired angles the stream asked for)") +
      (o.rate_hz > 0.0 ? ", resampled onto t = k / " + std::to_string(o.rate_hz) + " s"
                       : std::string(", every state sample at its cycle time")));
  for (const std::string& n : names) {
    rec.columns.push_back(host::columnName(n, host::AngleUnit::kRad));
  }
  rec.t_s = t_s;
  rec.values.resize(static_cast<Eigen::Index>(rows.size()),
                    static_cast<Eigen::Index>(names.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = 0; j < names.size(); ++j) {
      rec.values(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
    }
  }
  host::writeRecording(o.file, rec);
  std::cerr << "skillsynth record: " << t_s.size() << " samples, " << t_s.back() << " s -> "
            << o.file << "\n";
  if (o.json) {
    std::cout << nlohmann::json{{"file", o.file},
                                {"samples", t_s.size()},
                                {"duration_s", t_s.back()},
                                {"signal", o.signal},
                                {"joints", names}}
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
