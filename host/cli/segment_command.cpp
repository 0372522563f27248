// `skillsynth segment FILE.tsv...`: cuts motion-capture demonstrations into
// movements (issue 14) by vMCI (host/learn/vmci.hpp) or the speed-minima
// baseline, and writes the borders in the file's Frame numbers as the manual
// segmentations give them. With --score, each file is compared with its
// `<run>_manually_segmented.json` (precision and recall within a tolerance).

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "progress_bar.hpp"
#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/learn/change_point_score.hpp"
#include "skillsynth/host/learn/demonstration_segmentation.hpp"
#include "skillsynth/host/learn/manual_segmentation.hpp"
#include "skillsynth/host/learn/segmentation_plot.hpp"

namespace skillsynth::cli {
namespace {

namespace fs = std::filesystem;
using skillsynth::host::InputError;
namespace learn = skillsynth::host::learn;

/// +-3 samples at 20 Hz (issue 14's measure).
constexpr int kDefaultToleranceSamples = 3;

struct SegmentCliOptions {
  std::vector<std::string> files;
  std::string marker = "Hand top";
  std::string method = "vmci";
  std::string output;
  std::string plot;
  int step = learn::kDefaultDownsampleStep;
  int max_gap = 0;
  unsigned seed = 0;
  double fraction = learn::kDefaultMinimaFractionOfPeak;
  double min_duration_s = learn::kDefaultMinimaMinDurationS;
  bool score = false;
  int tolerance = kDefaultToleranceSamples;
  bool json = false;
  bool quiet = false;
};

nlohmann::json scoreJson(const learn::ChangePointScore& s) {
  return {{"detected", s.detected},
          {"manual", s.reference},
          {"matched", s.matched},
          {"precision", s.precision()},
          {"recall", s.recall()}};
}

/// Interior borders only (without the first and last sample, which every
/// method and the manual files share).
std::vector<int> interior(const std::vector<int>& v) {
  return v.size() > 2 ? std::vector<int>(v.begin() + 1, v.end() - 1) : std::vector<int>{};
}

int run(const SegmentCliOptions& o) {
  if ((!o.output.empty() || !o.plot.empty()) && o.files.size() != 1) {
    throw InputError("-o and --plot take one FILE.tsv (got " + std::to_string(o.files.size()) +
                     ")");
  }
  learn::SegmentationOptions so;
  so.method = learn::parseSegmentationMethod(o.method);
  so.vmci.seed = o.seed;
  so.minima.fraction_of_peak = o.fraction;
  so.minima.min_duration_s = o.min_duration_s;
  learn::DemonstrationOptions dopt;
  dopt.marker = o.marker;
  dopt.step = o.step;
  dopt.max_gap_samples = o.max_gap;

  nlohmann::json runs = nlohmann::json::array();
  learn::ChangePointScore all_total;
  learn::ChangePointScore inner_total;
  double seconds = 0.0;
  for (const auto& file : o.files) {
    const host::MocapRecording rec = host::readMocapTsv(file);
    const learn::Demonstration demo = learn::makeDemonstration(rec, dopt);
    std::vector<int> manual;
    if (o.score || !o.plot.empty()) {
      const std::string mpath = learn::manualSegmentationPathFor(file);
      if (fs::exists(mpath)) {
        manual = learn::framesToSamples(
            demo, learn::manualChangeFrames(learn::readManualSegmentation(mpath)));
      } else if (o.score) {
        throw InputError(host::locate(file, 0, "--score needs " + mpath));
      }
    }
    if (!o.quiet && so.method == learn::SegmentationMethod::kVmci) {
      std::cerr << "segment: " << file << " (" << demo.size() << " samples)\n";
      so.vmci.progress = [](int done, int total) {
        if (done % 10 == 0 || done == total) {
          progressBar(static_cast<std::size_t>(done), static_cast<std::size_t>(total));
        }
      };
    }
    const learn::Segmentation seg = learn::segmentDemonstration(demo, so);
    seconds += seg.seconds;
    nlohmann::json j;
    j["source"] = file;
    j["marker"] = o.marker;
    j["method"] = learn::segmentationMethodName(so.method);
    j["step"] = o.step;
    j["rate_hz"] = 1.0 / demo.periodS();
    j["samples"] = demo.size();
    j["change_point_samples"] = seg.change_samples;
    j["change_point_frames"] = seg.change_frames;
    nlohmann::json segments = nlohmann::json::array();
    for (std::size_t k = 0; k + 1 < seg.change_frames.size(); ++k) {
      segments.push_back(
          {{"start index", seg.change_frames[k]}, {"end index", seg.change_frames[k + 1]}});
    }
    j["segments"] = segments;
    j["seconds"] = seg.seconds;
    if (so.method == learn::SegmentationMethod::kVmci) {
      j["vmci"] = {{"seed", o.seed},
                   {"most_particles", seg.vmci.most_particles},
                   {"filter_runs", seg.vmci.filter_runs}};
    } else {
      j["minima"] = {{"fraction_of_peak", o.fraction}, {"min_duration_s", o.min_duration_s}};
    }
    if (o.score) {
      const auto all = learn::scoreChangePoints(seg.change_samples, manual, o.tolerance);
      const auto inner =
          learn::scoreChangePoints(interior(seg.change_samples), interior(manual), o.tolerance);
      all_total += all;
      inner_total += inner;
      j["manual_change_point_samples"] = manual;
      j["score"] = {{"tolerance_samples", o.tolerance},
                    {"all", scoreJson(all)},
                    {"interior", scoreJson(inner)}};
    }
    if (!o.output.empty()) {
      base::writeFileAtomically(o.output, j.dump(2) + "\n");
    }
    if (!o.plot.empty()) {
      learn::plotSegmentation(demo, seg, manual,
                              fs::path(file).filename().string() + ": " +
                                  learn::segmentationMethodName(so.method) + " segmentation",
                              o.plot);
    }
    if (!o.json) {
      std::cout << file << ": " << learn::segmentationMethodName(so.method) << ", "
                << seg.change_frames.size() - 1 << " segments, borders at frames";
      for (const int f : seg.change_frames) {
        std::cout << ' ' << f;
      }
      char line[160];
      std::snprintf(line, sizeof line, " (%.3f s)\n", seg.seconds);
      std::cout << line;
      if (o.score) {
        std::snprintf(line, sizeof line,
                      "  vs manual within %d samples: precision %.2f recall %.2f (interior %.2f "
                      "%.2f)\n",
                      o.tolerance, j["score"]["all"]["precision"].get<double>(),
                      j["score"]["all"]["recall"].get<double>(),
                      j["score"]["interior"]["precision"].get<double>(),
                      j["score"]["interior"]["recall"].get<double>());
        std::cout << line;
      }
    }
    runs.push_back(std::move(j));
  }
  if (o.json) {
    if (runs.size() == 1) {
      std::cout << runs.front().dump() << "\n";
    } else {
      nlohmann::json out;
      out["runs"] = runs;
      out["seconds"] = seconds;
      if (o.score) {
        out["score"] = {{"tolerance_samples", o.tolerance},
                        {"all", scoreJson(all_total)},
                        {"interior", scoreJson(inner_total)}};
      }
      std::cout << out.dump() << "\n";
    }
  } else if (o.files.size() > 1) {
    char line[200];
    std::snprintf(line, sizeof line, "%zu files, %.3f s", o.files.size(), seconds);
    std::cout << line;
    if (o.score) {
      std::snprintf(line, sizeof line,
                    "; all borders: precision %.3f recall %.3f; interior: precision %.3f recall "
                    "%.3f",
                    all_total.precision(), all_total.recall(), inner_total.precision(),
                    inner_total.recall());
      std::cout << line;
    }
    std::cout << "\n";
  }
  return kExitOk;
}

const CommandRegistration kRegistration{
    "segment", "cut mocap demonstrations into movements (vMCI or speed minima)",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<SegmentCliOptions>();
      sub.add_option("FILE", o->files, "Qualisys .tsv recordings")->required();
      sub.add_option("--marker", o->marker, "marker to segment (default \"Hand top\")");
      sub.add_option("--method", o->method, "vmci (default) or minima (the baseline)");
      sub.add_option("-o,--output", o->output,
                     "write the segments as JSON (one FILE): start/end index in Frame numbers");
      sub.add_option("--plot", o->plot, "PNG of speed and positions with the borders (one FILE)");
      sub.add_option("--step", o->step, "keep every STEP-th frame (default 3: 60 -> 20 Hz)")
          ->check(CLI::PositiveNumber);
      sub.add_option("--max-gap", o->max_gap,
                     "interpolate gaps of missing samples up to this many frames (default 0: "
                     "refuse any)")
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--seed", o->seed, "vMCI resampling seed (numpy RandomState; default 0)");
      sub.add_option("--fraction", o->fraction,
                     "minima: a border's speed is below this fraction of the peak (default 0.2)")
          ->check(CLI::Range(0.0, 1.0));
      sub.add_option("--min-duration", o->min_duration_s,
                     "minima: shortest segment, s (default 0.3)")
          ->check(CLI::NonNegativeNumber);
      sub.add_flag("--score", o->score,
                   "compare with <run>_manually_segmented.json beside each FILE");
      sub.add_option("--tolerance", o->tolerance,
                     "--score: a border matches within this many samples (default 3)")
          ->check(CLI::NonNegativeNumber);
      sub.add_flag("--json", o->json, "print one JSON object on standard output");
      sub.add_flag("-q,--quiet", o->quiet, "no progress bar on standard error");
      return [o]() -> int { return run(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
