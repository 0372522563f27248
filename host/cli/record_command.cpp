// `skillsynth record FILE.csv --duration S`: the measured joint positions of
// the JointState stream as a recording CSV (DESIGN.md format, `_rad`
// columns named after the controller's actuators) that `play` accepts.

#include <chrono>
#include <cstdint>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "skillsynth/host/dds/controller_client.hpp"
#include "skillsynth/host/dds/interrupt.hpp"
#include "skillsynth/host/dds/status_text.hpp"
#include "skillsynth/host/recording.hpp"

namespace skillsynth::cli {
namespace {

struct RecordOptions {
  std::string file;
  double duration_s = 0.0;
  double rate_hz = 0.0;  // 0: every state sample received
  double wait_s = 3.0;
  std::uint32_t domain = 0;
  std::string robot;
  bool json = false;
};

int runRecord(const RecordOptions& o) {
  host::dds::installInterruptHandler();
  const host::dds::Domain domain(o.domain);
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

  std::vector<double> t_s;
  std::vector<std::vector<double>> rows;
  std::int64_t first_ns = 0;
  std::uint64_t last_cycle = 0;
  double next_t_s = 0.0;
  const auto duration_ns = static_cast<std::int64_t>(o.duration_s * 1e9);
  // Wall bound: the stream may never start (controller stopped).
  const std::int64_t give_up_ns =
      host::dds::monotonicNs() + duration_ns + static_cast<std::int64_t>(o.wait_s * 1e9);
  std::vector<host::dds::State> batch;
  bool done = false;
  while (!done && !host::dds::interrupted() && host::dds::monotonicNs() < give_up_ns) {
    (void)state_reader.wait(std::chrono::milliseconds(20));
    batch.clear();
    state_reader.takeAll(batch);
    for (const auto& s : batch) {
      if ((!o.robot.empty() && host::dds::robotIdOf(s.robot_id) != o.robot) ||
          s.joint_count != names.size() || (!t_s.empty() && s.cycle <= last_cycle)) {
        continue;
      }
      if (t_s.empty()) {
        first_ns = s.stamp_ns;
      }
      if (s.stamp_ns - first_ns > duration_ns) {
        done = true;
        break;
      }
      const double t = static_cast<double>(s.stamp_ns - first_ns) * 1e-9;
      last_cycle = s.cycle;
      if (o.rate_hz > 0.0 && !t_s.empty() && t + 1e-9 < next_t_s) {
        continue;
      }
      next_t_s = t + (o.rate_hz > 0.0 ? 1.0 / o.rate_hz : 0.0);
      t_s.push_back(t);
      rows.emplace_back(s.position_rad, s.position_rad + names.size());
    }
  }
  if (t_s.empty()) {
    std::cerr << "skillsynth record: no joint state received\n";
    return kExitFailed;
  }
  host::Recording rec;
  rec.comments.push_back("recorded by skillsynth record from robot " +
                         host::dds::robotIdOf(status->robot_id) + " (measured positions)");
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
                                {"joints", names}}
                     .dump()
              << "\n";
  }
  return kExitOk;
}

const CommandRegistration kRegistration{
    "record", "record the controller's measured joint positions as a recording CSV",
    [](CLI::App& sub) {
      auto o = std::make_shared<RecordOptions>();
      sub.add_option("file", o->file, "output recording CSV")->required();
      sub.add_option("--duration", o->duration_s, "seconds of state to record")
          ->required()
          ->check(CLI::PositiveNumber);
      sub.add_option("--rate", o->rate_hz, "keep at most this many samples per second")
          ->check(CLI::PositiveNumber);
      sub.add_option("--wait", o->wait_s, "seconds to wait for the controller")
          ->capture_default_str()
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--domain", o->domain, "DDS domain id")->capture_default_str();
      sub.add_option("--robot", o->robot, "robot id (default: any controller)");
      sub.add_flag("--json", o->json, "print a JSON summary on stdout");
      return [o] { return runRecord(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
