#include "learn_report.hpp"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <utility>

namespace skillsynth::cli {

void RobotTally::add(TransferOutcome outcome) {
  ++total;
  for (const auto& k : outcome.failure_kinds) {
    ++reasons[k];
  }
  if (!outcome.embodied) {
    return;
  }
  mapping_cpu_ms.push_back(outcome.mapping_cpu_ms);
  seconds += outcome.mapping_s;
  mapping_ms.push_back(1000.0 * outcome.mapping_s);
  if (outcome.path) {
    paths.push_back(std::move(*outcome.path));
  }
  if (outcome.transferred) {
    ++transferred;
    dtw_sum += outcome.average_dtw_m;
    dtw_mapping_sum += outcome.average_dtw_mapping_m;
    ++dtw_count;
  }
  if (outcome.time_scale_needed) {
    time_scales.push_back(*outcome.time_scale_needed);
  }
}

bool LearnResults::allTransferred() const {
  return std::all_of(robots.begin(), robots.end(),
                     [](const RobotTally& t) { return t.transferred == t.total; });
}

nlohmann::json perSegmentRow(const LearnSegment& segment, const std::string& robot,
                             const TransferOutcome& outcome) {
  nlohmann::json row = {
      {"run", segment.run}, {"segment", segment.index}, {"label", segment.label}, {"robot", robot}};
  row["ok"] = outcome.transferred;
  row["failures"] = outcome.failures;
  if (!outcome.embodied) {
    return row;
  }
  row["mapping_cpu_ms"] = outcome.mapping_cpu_ms;
  row["mapping_ms"] = 1000.0 * outcome.mapping_s;
  row["offset_m"] = {outcome.offset_m.x(), outcome.offset_m.y(), outcome.offset_m.z()};
  if (outcome.transferred) {
    row["average_dtw_m"] = outcome.average_dtw_m;
    row["average_dtw_mapping_m"] = outcome.average_dtw_mapping_m;
  }
  if (outcome.time_scale_needed) {
    row["time_scale_needed"] = *outcome.time_scale_needed;
  }
  return row;
}

double medianOf(std::vector<double> v) {
  if (v.empty()) {
    return 0.0;
  }
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

nlohmann::json robotReportJson(const RobotTally& st) {
  return {{"transferred", st.transferred},
          {"total", st.total},
          {"failure_reasons", st.reasons},
          {"mean_average_dtw_m",
           st.dtw_count > 0 ? nlohmann::json(st.dtw_sum / st.dtw_count) : nlohmann::json(nullptr)},
          {"mean_average_dtw_mapping_m", st.dtw_count > 0
                                             ? nlohmann::json(st.dtw_mapping_sum / st.dtw_count)
                                             : nlohmann::json(nullptr)},
          {"mapping_s_total", st.seconds},
          {"mapping_ms_median", medianOf(st.mapping_ms)},
          {"mapping_cpu_ms_median", medianOf(st.mapping_cpu_ms)},
          {"mapping_cpu_ms_mean",
           st.mapping_cpu_ms.empty()
               ? 0.0
               : std::accumulate(st.mapping_cpu_ms.begin(), st.mapping_cpu_ms.end(), 0.0) /
                     static_cast<double>(st.mapping_cpu_ms.size())},
          {"velocity_only_failures",
           {{"count", st.time_scales.size()},
            {"time_scale_needed_median", medianOf(st.time_scales)},
            {"within_time_scale_1_5", std::count_if(st.time_scales.begin(), st.time_scales.end(),
                                                    [](double v) { return v <= 1.5; })}}},
          {"mapping_ms_mean",
           st.mapping_ms.empty() ? 0.0
                                 : 1000.0 * st.seconds / static_cast<double>(st.mapping_ms.size())},
          {"mapping_ms_max", st.mapping_ms.empty()
                                 ? 0.0
                                 : *std::max_element(st.mapping_ms.begin(), st.mapping_ms.end())}};
}

nlohmann::json learnReportJson(const LearnCliOptions& o, const LearnResults& results,
                               const std::vector<std::string>& plots) {
  nlohmann::json report;
  report["directory"] = o.dir;
  report["segmentation"] = "manual";
  report["segments"] = results.segments;
  report["cma_seed"] = o.seed;
  report["free_parameters"] = o.free;
  report["transferred_to_all_robots"] = results.transferred_to_all;
  report["plots"] = plots;
  report["robots"] = nlohmann::json::object();
  for (const auto& tally : results.robots) {
    report["robots"][tally.robot] = robotReportJson(tally);
  }
  report["per_segment"] = results.per_segment;
  return report;
}

void printLearnSummary(std::ostream& out, const LearnResults& results,
                       const std::string& report_path) {
  out << "learn: " << results.segments << " segments, report in " << report_path
      << "; transferred to all " << results.robots.size()
      << " robots: " << results.transferred_to_all << "\n";
  for (const auto& st : results.robots) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "  %-8s transferred %d / %d, mean average DTW %.2f mm, mapping %.1f ms "
                  "median (CPU %.1f ms, %.1f s wall in all)\n",
                  st.robot.c_str(), st.transferred, st.total,
                  st.dtw_count > 0 ? 1000.0 * st.dtw_sum / st.dtw_count : 0.0,
                  medianOf(st.mapping_ms), medianOf(st.mapping_cpu_ms), st.seconds);
    out << line;
    for (const auto& [reason, count] : st.reasons) {
      out << "    " << reason << ": " << count << " segments\n";
    }
    if (!st.time_scales.empty()) {
      std::snprintf(line, sizeof line,
                    "    velocity alone: %zu segments, %.2f times slower would do (median)\n",
                    st.time_scales.size(), medianOf(st.time_scales));
      out << line;
    }
  }
}

}  // namespace skillsynth::cli
