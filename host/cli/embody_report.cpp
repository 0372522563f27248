#include "embody_report.hpp"

#include <cstdio>
#include <vector>

namespace skillsynth::cli {

host::Recording embodiedRecording(const EmbodyCliOptions& o,
                                  const host::learn::EmbodimentTarget& target,
                                  const host::learn::EmbodimentResult& r) {
  host::Recording rec;
  rec.comments.push_back("skillsynth embody " + o.segment + " --robot " + o.robot);
  rec.comments.push_back(r.ok() ? "all checks passed" : "FAILED: " + r.failures.front());
  for (const auto& name : target.joint_names) {
    rec.columns.push_back(host::columnName(name, host::AngleUnit::kRad));
  }
  rec.t_s = r.mapped.t_s;
  rec.values = r.q_rad;
  return rec;
}

nlohmann::json embodyReportJson(const EmbodyCliOptions& o, const std::string& robot,
                                const host::learn::EmbodimentResult& r, bool written) {
  nlohmann::json j;
  j["segment"] = o.segment;
  j["robot"] = robot;
  j["output"] = written ? nlohmann::json(o.output) : nlohmann::json(nullptr);
  j["ok"] = r.ok();
  j["failures"] = r.failures;
  j["unchecked"] = r.unchecked;
  j["samples"] = r.samples;
  j["reachable"] = r.reachable;
  j["colliding"] = r.colliding;
  j["offset_m"] = {r.parameters.offset_m.x(), r.parameters.offset_m.y(), r.parameters.offset_m.z()};
  j["euler_rad"] = {r.parameters.euler_rad.x(), r.parameters.euler_rad.y(),
                    r.parameters.euler_rad.z()};
  j["scale"] = r.parameters.scale;
  j["objective"] = r.terms.value;
  j["reachable_fraction_objective"] = r.terms.reachable_fraction;
  j["max_deviation_m"] = r.max_deviation_m;
  j["max_velocity_rad_s"] = std::vector<double>(
      r.max_velocity_rad_s.data(), r.max_velocity_rad_s.data() + r.max_velocity_rad_s.size());
  j["evaluations"] = r.evaluations;
  j["optimisation_s"] = r.optimisation_s;
  j["total_s"] = r.total_s;
  j["plot"] = o.plot.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.plot);
  return j;
}

void printEmbodyReport(std::ostream& out, const EmbodyCliOptions& o, const std::string& robot,
                       const host::learn::EmbodimentResult& r, bool written) {
  char line[256];
  std::snprintf(line, sizeof line,
                "embody: %s -> %s, %d samples; b = (%.3f, %.3f, %.3f) m, s = %.3f\n",
                o.segment.c_str(), robot.c_str(), r.samples, r.parameters.offset_m.x(),
                r.parameters.offset_m.y(), r.parameters.offset_m.z(), r.parameters.scale);
  out << line;
  std::snprintf(line, sizeof line,
                "  reachable %d of %d, self-colliding %d, largest deviation "
                "after smoothing "
                "%.1f mm\n  CMA-ES %ld evaluations, %.3f s (total %.3f s)\n",
                r.reachable, r.samples, r.colliding, 1000.0 * r.max_deviation_m, r.evaluations,
                r.optimisation_s, r.total_s);
  out << line;
  for (const auto& f : r.failures) {
    out << "  FAILED " << f << "\n";
  }
  for (const auto& u : r.unchecked) {
    out << "  not checked: " << u << "\n";
  }
  out << (written ? "  wrote " + o.output : "  nothing written (--write-failed writes it)") << "\n";
  if (!o.plot.empty()) {
    out << "  plot " << o.plot << "\n";
  }
}

}  // namespace skillsynth::cli
