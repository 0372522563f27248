#include "segment_report.hpp"

#include <cstdio>

namespace skillsynth::cli {

namespace learn = host::learn;

namespace {

nlohmann::json scoreJson(const learn::ChangePointScore& s) {
  return {{"detected", s.detected},
          {"manual", s.reference},
          {"matched", s.matched},
          {"precision", s.precision()},
          {"recall", s.recall()}};
}

/// Interior borders only (without the first and last sample).
std::vector<int> interior(const std::vector<int>& v) {
  return v.size() > 2 ? std::vector<int>(v.begin() + 1, v.end() - 1) : std::vector<int>{};
}

}  // namespace

SegmentScore& SegmentScore::operator+=(const SegmentScore& other) {
  all += other.all;
  interior += other.interior;
  return *this;
}

SegmentScore scoreSegmentation(const std::vector<int>& detected, const std::vector<int>& manual,
                               int tolerance) {
  return {learn::scoreChangePoints(detected, manual, tolerance),
          learn::scoreChangePoints(interior(detected), interior(manual), tolerance)};
}

nlohmann::json segmentScoreJson(const SegmentScore& score, int tolerance) {
  return {{"tolerance_samples", tolerance},
          {"all", scoreJson(score.all)},
          {"interior", scoreJson(score.interior)}};
}

nlohmann::json segmentationJson(const std::string& file, const SegmentCliOptions& o,
                                learn::SegmentationMethod method,
                                const learn::Demonstration& demonstration,
                                const learn::Segmentation& segmentation) {
  nlohmann::json j;
  j["source"] = file;
  j["marker"] = o.marker;
  j["method"] = learn::segmentationMethodName(method);
  j["step"] = o.step;
  j["rate_hz"] = 1.0 / demonstration.periodS();
  j["samples"] = demonstration.size();
  j["change_point_samples"] = segmentation.change_samples;
  j["change_point_frames"] = segmentation.change_frames;
  nlohmann::json segments = nlohmann::json::array();
  const std::vector<int>& frames = segmentation.change_frames;
  for (std::size_t k = 0; k + 1 < frames.size(); ++k) {
    segments.push_back({{"start index", frames[k]}, {"end index", frames[k + 1]}});
  }
  j["segments"] = segments;
  j["seconds"] = segmentation.seconds;
  if (method == learn::SegmentationMethod::kVmci) {
    j["vmci"] = {{"seed", o.seed},
                 {"most_particles", segmentation.vmci.most_particles},
                 {"filter_runs", segmentation.vmci.filter_runs}};
  } else {
    j["minima"] = {{"fraction_of_peak", o.fraction}, {"min_duration_s", o.min_duration_s}};
  }
  return j;
}

void printSegmentation(std::ostream& out, const std::string& file, learn::SegmentationMethod method,
                       const learn::Segmentation& segmentation, const SegmentScore* score,
                       int tolerance) {
  out << file << ": " << learn::segmentationMethodName(method) << ", "
      << segmentation.change_frames.size() - 1 << " segments, borders at frames";
  for (const int f : segmentation.change_frames) {
    out << ' ' << f;
  }
  char line[160];
  std::snprintf(line, sizeof line, " (%.3f s)\n", segmentation.seconds);
  out << line;
  if (score != nullptr) {
    std::snprintf(line, sizeof line,
                  "  vs manual within %d samples: precision %.2f recall %.2f (interior %.2f "
                  "%.2f)\n",
                  tolerance, score->all.precision(), score->all.recall(),
                  score->interior.precision(), score->interior.recall());
    out << line;
  }
}

nlohmann::json segmentRunsJson(const nlohmann::json& runs, const SegmentTotals& totals, bool scored,
                               int tolerance) {
  if (runs.size() == 1) {
    return runs.front();
  }
  nlohmann::json out;
  out["runs"] = runs;
  out["seconds"] = totals.seconds;
  if (scored) {
    out["score"] = segmentScoreJson(totals.score, tolerance);
  }
  return out;
}

void printSegmentTotals(std::ostream& out, std::size_t files, const SegmentTotals& totals,
                        bool scored) {
  char line[200];
  std::snprintf(line, sizeof line, "%zu files, %.3f s", files, totals.seconds);
  out << line;
  if (scored) {
    const SegmentScore& s = totals.score;
    std::snprintf(line, sizeof line,
                  "; all borders: precision %.3f recall %.3f; interior: precision %.3f recall "
                  "%.3f",
                  s.all.precision(), s.all.recall(), s.interior.precision(), s.interior.recall());
    out << line;
  }
  out << "\n";
}

}  // namespace skillsynth::cli
