// `skillsynth learn DIR --robots ur5,ur10,iiwa7 -o OUT/`: every labelled
// segment of every demonstration in DIR mapped onto each robot (embodiment
// mapping), imitated by a DMP, and compared with the demonstration by the
// average DTW distance (issue 15). The segments come from the manual
// segmentation beside each recording (`<run>_manually_segmented.json`);
// `skillsynth segment` (vMCI) and `classify` (1-NN) give automatic ones.

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "learn_inputs.hpp"
#include "learn_options.hpp"
#include "learn_report.hpp"
#include "learn_transfer.hpp"
#include "progress_bar.hpp"
#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/learn/embodiment_plot.hpp"

namespace skillsynth::cli {
namespace {

namespace fs = std::filesystem;
using skillsynth::host::InputError;
namespace learn = skillsynth::host::learn;

/// Every segment onto every robot, with the progress bar on standard error.
LearnResults transferAll(const LabelledRecordings& inputs,
                         const std::vector<learn::EmbodimentTarget>& targets,
                         const TransferSettings& settings) {
  LearnResults results;
  results.segments = inputs.segments.size();
  for (const auto& target : targets) {
    results.robots.emplace_back().robot = target.name();
  }
  std::size_t done = 0;
  const std::size_t total = inputs.segments.size() * targets.size();
  std::cerr << "skillsynth learn: " << inputs.segments.size() << " segments from "
            << inputs.recordings.size() << " recordings onto " << targets.size() << " robots\n";
  for (const auto& seg : inputs.segments) {
    learn::PoseTrajectory demo = demonstrationOf(inputs, seg);
    bool on_all = true;
    for (std::size_t r = 0; r < targets.size(); ++r) {
      holdToolOrientation(demo, targets[r]);
      TransferOutcome outcome = transferSegment(seg, demo, targets[r], settings);
      on_all = on_all && outcome.transferred;
      results.per_segment.push_back(perSegmentRow(seg, targets[r].name(), outcome));
      results.robots[r].add(std::move(outcome));
      progressBar(++done, total);
    }
    results.transferred_to_all += on_all ? 1 : 0;
  }
  return results;
}

/// --plot: OUT/<robot>_workspace.png of every robot; returns their paths.
std::vector<std::string> drawWorkspaces(const LearnCliOptions& o,
                                        const std::vector<learn::EmbodimentTarget>& targets,
                                        const LearnResults& results) {
  std::vector<std::string> plots;
  for (std::size_t r = 0; r < targets.size(); ++r) {
    const auto& st = results.robots[r];
    const std::string png = (fs::path(o.output) / (targets[r].name() + "_workspace.png")).string();
    char title[240];
    std::snprintf(title, sizeof title, "skillsynth learn: %s, %d of %d segments transferred (%s)",
                  targets[r].name().c_str(), st.transferred, st.total, o.dir.c_str());
    try {
      learn::plotWorkspace(targets[r], st.paths, title, png);
    } catch (const std::runtime_error& e) {
      throw InputError(std::string("--plot: ") + e.what());
    }
    plots.push_back(png);
  }
  return plots;
}

int run(const LearnCliOptions& o) {
  const FreeMapParameters free = parseFreeMapParameters(o.free);
  const auto runs = findRecordings(o.dir);
  const auto targets = loadTargets(o.robots, o.config_dir);
  fs::create_directories(o.output);
  const LabelledRecordings inputs = readLabelledRecordings(runs, o.max_segments);
  const LearnResults results = transferAll(inputs, targets, transferSettings(o, free));
  const std::vector<std::string> plots =
      o.plot ? drawWorkspaces(o, targets, results) : std::vector<std::string>{};
  const nlohmann::json report = learnReportJson(o, results, plots);
  const std::string report_path = (fs::path(o.output) / "report.json").string();
  base::writeFileAtomically(report_path, report.dump(2) + "\n");
  if (o.json) {
    nlohmann::json brief = report;
    brief.erase("per_segment");
    std::cout << brief.dump() << "\n";
  } else {
    printLearnSummary(std::cout, results, report_path);
  }
  return results.allTransferred() ? kExitOk : kExitFailed;
}

const CommandRegistration kRegistration{
    "learn", "map every labelled demonstration segment onto robots, imitate by DMPs, report DTW",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<LearnCliOptions>();
      sub.add_option("DIR", o->dir, "folder of mocap .tsv files with <run>_manually_segmented.json")
          ->required();
      sub.add_option("--robots", o->robots, "robot names, comma-separated (config/<name>.yaml)");
      sub.add_option("--config-dir", o->config_dir,
                     "where the robot YAML files are (default config)");
      sub.add_option("-o,--output", o->output, "output folder (joints, DMPs, report.json)")
          ->required();
      sub.add_option("--max-segments", o->max_segments, "use only the first N segments (0: all)");
      sub.add_option("--seed", o->seed, "CMA-ES seed of every mapping (default 1)");
      sub.add_option("--free", o->free,
                     "free map parameters: offset, rotation, scale, comma-separated (default "
                     "offset, as the paper)");
      sub.add_flag("--plot", o->plot,
                   "draw OUT/<robot>_workspace.png: every segment's path in the robot's workspace "
                   "(gnuplot)");
      sub.add_flag("--json", o->json,
                   "print one JSON object (the report without per-segment rows)");
      return [o]() -> int { return run(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
