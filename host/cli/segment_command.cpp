// `skillsynth segment FILE.tsv...`: cuts motion-capture demonstrations into
// movements (issue 14) by vMCI (host/learn/vmci.hpp) or the speed-minima
// baseline, and writes the borders in the file's Frame numbers as the manual
// segmentations give them. With --score, each file is compared with its
// `<run>_manually_segmented.json` (precision and recall within a tolerance).

#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "segment_options.hpp"
#include "segment_report.hpp"
#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/learn/demonstration_segmentation.hpp"
#include "skillsynth/host/learn/manual_segmentation.hpp"
#include "skillsynth/host/learn/segmentation_plot.hpp"

namespace skillsynth::cli {
namespace {

namespace fs = std::filesystem;
using skillsynth::host::InputError;
namespace learn = skillsynth::host::learn;

/// The manual borders beside `file` as samples of `demo`, when --score or
/// --plot wants them; --score without the manual file is bad input, --plot
/// draws without them.
std::vector<int> manualBorders(const std::string& file, const learn::Demonstration& demo,
                               const SegmentCliOptions& o) {
  if (!o.score && o.plot.empty()) {
    return {};
  }
  const std::string mpath = learn::manualSegmentationPathFor(file);
  if (fs::exists(mpath)) {
    return learn::framesToSamples(demo,
                                  learn::manualChangeFrames(learn::readManualSegmentation(mpath)));
  }
  if (o.score) {
    throw InputError(host::locate(file, 0, "--score needs " + mpath));
  }
  return {};
}

/// One file segmented: its JSON returned (with its score under --score,
/// added to `totals`), written by -o, drawn by --plot, and its lines printed
/// unless --json.
nlohmann::json segmentFile(const std::string& file, const SegmentCliOptions& o,
                           const learn::SegmentationOptions& so,
                           const learn::DemonstrationOptions& dopt, SegmentTotals& totals) {
  const host::MocapRecording rec = host::readMocapTsv(file);
  const learn::Demonstration demo = learn::makeDemonstration(rec, dopt);
  const std::vector<int> manual = manualBorders(file, demo, o);
  if (!o.quiet && so.method == learn::SegmentationMethod::kVmci) {
    std::cerr << "segment: " << file << " (" << demo.size() << " samples)\n";
  }
  const learn::Segmentation seg = learn::segmentDemonstration(demo, so);
  totals.seconds += seg.seconds;
  nlohmann::json j = segmentationJson(file, o, so.method, demo, seg);
  std::optional<SegmentScore> score;
  if (o.score) {
    score = scoreSegmentation(seg.change_samples, manual, o.tolerance);
    totals.score += *score;
    j["manual_change_point_samples"] = manual;
    j["score"] = segmentScoreJson(*score, o.tolerance);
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
    printSegmentation(std::cout, file, so.method, seg, score ? &*score : nullptr, o.tolerance);
  }
  return j;
}

int run(const SegmentCliOptions& o) {
  checkSegmentOutputs(o);
  const learn::SegmentationOptions so = segmentationOptions(o);
  const learn::DemonstrationOptions dopt = demonstrationOptions(o);
  nlohmann::json runs = nlohmann::json::array();
  SegmentTotals totals;
  for (const auto& file : o.files) {
    runs.push_back(segmentFile(file, o, so, dopt, totals));
  }
  if (o.json) {
    std::cout << segmentRunsJson(runs, totals, o.score, o.tolerance).dump() << "\n";
  } else if (o.files.size() > 1) {
    printSegmentTotals(std::cout, o.files.size(), totals, o.score);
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
