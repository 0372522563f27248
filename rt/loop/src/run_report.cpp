#include "skillsynth/rt/run_report.hpp"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numbers>

namespace skillsynth::rt {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

nlohmann::json latencyJson(const LatencyStats& s) {
  return nlohmann::json{{"count", s.count},     {"overflows", s.overflows}, {"min_us", s.min_us},
                        {"avg_us", s.avg_us},   {"p50_us", s.p50_us},       {"p99_us", s.p99_us},
                        {"p999_us", s.p999_us}, {"max_us", s.max_us}};
}

std::string latencyLine(const char* what, const LatencyStats& s) {
  char line[200];
  std::snprintf(line, sizeof line,
                "  %-8s min %7.1f  avg %7.1f  p50 %6.0f  p99 %6.0f  p99.9 %6.0f  max %8.1f us"
                " (%llu values)\n",
                what, s.min_us, s.avg_us, s.p50_us, s.p99_us, s.p999_us, s.max_us,
                static_cast<unsigned long long>(s.count));
  return line;
}

}  // namespace

void fillFromExecutive(RunReport& report, const CyclicExecutive& executive,
                       const StatusSnapshot& status, const hal::RobotConfig& config) {
  report.period_ns = executive.options().period_ns;
  report.free_run = executive.options().mode == ClockMode::kFreeRun;
  report.stats = executive.stats();
  report.duration_s =
      static_cast<double>(report.stats.last_cycle_ns - report.stats.first_cycle_ns) * 1e-9;
  report.wakeup = executive.wakeupLatency().stats();
  report.compute = executive.computeTime().stats();
  report.state = status.state;
  report.fault = status.fault;
  report.fault_joint = status.fault_joint;
  const TrackingError& tracking = executive.trackingError();
  report.tracking_samples = tracking.samples();
  report.tracking.clear();
  for (std::size_t j = 0; j < config.actuators.size(); ++j) {
    const JointTrackingError e = tracking.joint(static_cast<std::uint32_t>(j));
    report.tracking.push_back(
        JointTrackingReport{config.actuators[j].name, e.rms_rad, e.max_abs_rad});
  }
}

std::string toJson(const RunReport& r) {
  nlohmann::json steps = nlohmann::json::array();
  for (const RtStepResult& s : r.rt_steps) {
    steps.push_back({{"step", std::string(toString(s.step))},
                     {"ok", s.ok},
                     {"skipped", s.skipped},
                     {"errno", s.error},
                     {"detail", s.detail}});
  }
  nlohmann::json tracking = nlohmann::json::array();
  double worst_rms = 0.0;
  double worst_max = 0.0;
  for (const JointTrackingReport& t : r.tracking) {
    tracking.push_back({{"joint", t.name},
                        {"rms_rad", t.rms_rad},
                        {"max_rad", t.max_abs_rad},
                        {"rms_deg", t.rms_rad * kDegPerRad},
                        {"max_deg", t.max_abs_rad * kDegPerRad}});
    worst_rms = std::max(worst_rms, t.rms_rad);
    worst_max = std::max(worst_max, t.max_abs_rad);
  }
  const ExecutiveStats& s = r.stats;
  nlohmann::json j{
      {"robot", r.robot},
      {"robot_file", r.robot_file},
      {"hal", r.hal},
      {"reference", r.reference},
      {"interpolation", r.interpolation},
      {"clock", r.free_run ? "free_run" : "real_time"},
      {"period_ns", r.period_ns},
      {"duration_s", r.duration_s},
      {"rt_ok", r.rt_ok},
      {"rt_setup", steps},
      {"cycles", s.cycles},
      {"overruns", s.overruns},
      {"skipped_periods", s.skipped_periods},
      {"state_samples_dropped", s.state_samples_dropped},
      {"hal_read_errors", s.hal_read_errors},
      {"hal_write_errors", s.hal_write_errors},
      {"rt_thread_minor_faults", s.rt_thread_minor_faults},
      {"rt_thread_major_faults", s.rt_thread_major_faults},
      {"wakeup", latencyJson(r.wakeup)},
      {"compute", latencyJson(r.compute)},
      {"safety_state", std::string(toString(r.state))},
      {"fault", std::string(toString(r.fault))},
      {"fault_joint", r.fault_joint},
      {"stop_signal", r.stop_signal},
      {"final_safe_cycle", s.final_safe_cycle},
      {"final_outputs_safe", r.final_outputs_safe},
      {"sleep_errors", s.sleep_errors},
      {"max_stall_ns", s.max_stall_ns},
      {"setpoints_sent", r.setpoints_sent},
      {"setpoints_rejected", r.setpoints_rejected},
      {"tracking_samples", r.tracking_samples},
      {"tracking_rms_max_rad", worst_rms},
      {"tracking_max_rad", worst_max},
      {"tracking", tracking},
  };
  return j.dump(2) + "\n";
}

void printSummary(std::ostream& out, const RunReport& r) {
  char line[256];
  std::snprintf(line, sizeof line,
                "skillsynth-rt: %s (%s) on hal %s, reference %s, interpolation %s, %s clock\n",
                r.robot.c_str(), r.robot_file.c_str(), r.hal.c_str(), r.reference.c_str(),
                r.interpolation.c_str(), r.free_run ? "simulated (free-run)" : "real-time");
  out << line;
  std::snprintf(line, sizeof line,
                "  %llu cycles of %.0f us over %.2f s, %llu overruns (%llu periods skipped), "
                "%llu state samples dropped, RT thread minor faults %lld\n",
                static_cast<unsigned long long>(r.stats.cycles),
                static_cast<double>(r.period_ns) / 1000.0, r.duration_s,
                static_cast<unsigned long long>(r.stats.overruns),
                static_cast<unsigned long long>(r.stats.skipped_periods),
                static_cast<unsigned long long>(r.stats.state_samples_dropped),
                static_cast<long long>(r.stats.rt_thread_minor_faults));
  out << line;
  if (!r.free_run) {
    out << latencyLine("wake-up", r.wakeup);
  }
  out << latencyLine("compute", r.compute);
  std::snprintf(line, sizeof line, "  safety %s, fault %s%s; setpoints sent %llu, rejected %llu\n",
                std::string(toString(r.state)).c_str(), std::string(toString(r.fault)).c_str(),
                r.fault == FaultCode::kNone
                    ? ""
                    : (" (actuator " + std::to_string(r.fault_joint) + ")").c_str(),
                static_cast<unsigned long long>(r.setpoints_sent),
                static_cast<unsigned long long>(r.setpoints_rejected));
  out << line;
  double worst_rms = 0.0;
  double worst_max = 0.0;
  std::string worst_name = "-";
  for (const JointTrackingReport& t : r.tracking) {
    if (t.rms_rad >= worst_rms) {
      worst_rms = t.rms_rad;
      worst_name = t.name;
    }
    worst_max = std::max(worst_max, t.max_abs_rad);
  }
  std::snprintf(line, sizeof line,
                "  tracking over %llu ENABLED cycles: worst RMS %.4f rad (%.3f deg, %s), "
                "worst max %.4f rad (%.3f deg)\n",
                static_cast<unsigned long long>(r.tracking_samples), worst_rms,
                worst_rms * kDegPerRad, worst_name.c_str(), worst_max, worst_max * kDegPerRad);
  out << line;
  if (!r.rt_ok) {
    out << "  RT set-up incomplete (ran with --allow-non-rt):\n";
    for (const RtStepResult& s : r.rt_steps) {
      if (!s.ok) {
        out << "    " << toString(s.step) << ": " << s.detail << "\n";
      }
    }
  }
}

}  // namespace skillsynth::rt
