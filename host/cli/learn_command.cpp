// `skillsynth learn DIR --robots ur5,ur10,iiwa7 -o OUT/`: every labelled
// segment of every demonstration in DIR mapped onto each robot (embodiment
// mapping), imitated by a DMP, and compared with the demonstration by the
// average DTW distance (issue 15). The segments come from the manual
// segmentation beside each recording (`<run>_manually_segmented.json`);
// `skillsynth segment` (vMCI) and `classify` (1-NN) give automatic ones.

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "progress_bar.hpp"
#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/learn/dmp.hpp"
#include "skillsynth/host/learn/dtw.hpp"
#include "skillsynth/host/learn/embodiment.hpp"
#include "skillsynth/host/learn/embodiment_plot.hpp"
#include "skillsynth/host/learn/hand_pose_trajectory.hpp"
#include "skillsynth/host/learn/manual_segmentation.hpp"
#include "skillsynth/host/recording.hpp"

namespace skillsynth::cli {
namespace {

namespace fs = std::filesystem;
using skillsynth::host::InputError;
namespace learn = skillsynth::host::learn;

struct LearnCliOptions {
  std::string dir;
  std::string robots = "ur5,ur10,iiwa7";
  std::string config_dir = "config";
  std::string output;
  int max_segments = 0;
  unsigned seed = 1;
  std::string free = "offset";
  bool plot = false;
  bool json = false;
};

struct Segment {
  std::string run;
  int index = 0;
  int first_frame = 0;
  int last_frame = 0;
  std::string label;
};

/// CPU time of this thread (s): on a machine shared with builds the wall
/// time of a mapping says more about the load than about the mapping.
double threadCpuSeconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::vector<std::string> splitCommas(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) {
      out.push_back(item);
    }
  }
  return out;
}

int run(const LearnCliOptions& o) {
  for (const auto& f : splitCommas(o.free)) {
    if (f != "offset" && f != "rotation" && f != "scale") {
      throw InputError("--free: unknown parameter '" + f + "' (offset, rotation, scale)");
    }
  }
  if (!fs::is_directory(o.dir)) {
    throw InputError(o.dir + ": not a directory");
  }
  std::vector<fs::path> runs;
  for (const auto& e : fs::directory_iterator(o.dir)) {
    if (e.path().extension() == ".tsv") {
      runs.push_back(e.path());
    }
  }
  std::sort(runs.begin(), runs.end());
  if (runs.empty()) {
    throw InputError(o.dir + ": no .tsv recordings");
  }
  std::vector<learn::EmbodimentTarget> targets;
  for (const auto& name : splitCommas(o.robots)) {
    targets.push_back(
        learn::loadEmbodimentTarget((fs::path(o.config_dir) / (name + ".yaml")).string()));
  }
  if (targets.empty()) {
    throw InputError("--robots: no robot named");
  }
  fs::create_directories(o.output);
  // Recordings and their segments.
  std::map<std::string, host::MocapRecording> recordings;
  std::vector<Segment> segments;
  for (const auto& path : runs) {
    const std::string stem = path.stem().string();
    const fs::path seg_path = learn::manualSegmentationPathFor(path.string());
    if (!fs::exists(seg_path)) {
      std::cerr << "skillsynth learn: " << path.string() << ": no " << seg_path.filename().string()
                << ", skipped (learn takes the manual segmentation; `skillsynth segment` and "
                   "`classify` cut and label a recording automatically)\n";
      continue;
    }
    recordings.emplace(stem, host::readMocapTsv(path.string()));
    int index = 0;
    for (const auto& s : learn::readManualSegmentation(seg_path.string())) {
      Segment seg;
      seg.run = stem;
      seg.index = index++;
      seg.first_frame = s.first_frame;
      seg.last_frame = s.last_frame;
      seg.label = s.label;
      segments.push_back(seg);
    }
  }
  if (o.max_segments > 0 && static_cast<int>(segments.size()) > o.max_segments) {
    segments.resize(static_cast<std::size_t>(o.max_segments));
  }
  struct RobotStats {
    int transferred = 0;
    int total = 0;
    std::map<std::string, int> reasons;
    double dtw_sum = 0.0;
    double dtw_mapping_sum = 0.0;
    int dtw_count = 0;
    double seconds = 0.0;
    std::vector<double> mapping_ms;
    std::vector<double> mapping_cpu_ms;
    std::vector<double> time_scales;          ///< of segments failing on velocity alone
    std::vector<learn::WorkspacePath> paths;  ///< for --plot
  };
  std::vector<RobotStats> stats(targets.size());
  nlohmann::json per_segment = nlohmann::json::array();
  int transferred_to_all = 0;
  std::size_t done = 0;
  const std::size_t total = segments.size() * targets.size();
  std::cerr << "skillsynth learn: " << segments.size() << " segments from " << recordings.size()
            << " recordings onto " << targets.size() << " robots\n";
  for (const auto& seg : segments) {
    learn::PoseTrajectory demo;
    try {
      demo = learn::handPoseTrajectory(recordings.at(seg.run), seg.first_frame, seg.last_frame);
    } catch (const InputError& e) {
      throw InputError(seg.run + " segment " + std::to_string(seg.index) + ": " + e.what());
    }
    bool on_all = true;
    for (std::size_t r = 0; r < targets.size(); ++r) {
      const auto& target = targets[r];
      // The tool keeps one orientation: the description's (embodiment:
      // tool_rotvec_rad), else pointing down, rotation vector (pi, 0, 0).
      const Eigen::Matrix3d tool_rotation =
          skillsynth::host::kinematics::rotationFromVector(target.tool_rotvec_rad);
      for (auto& p : demo.poses) {
        p.linear() = tool_rotation;
      }
      auto& st = stats[r];
      ++st.total;
      nlohmann::json entry = {
          {"run", seg.run}, {"segment", seg.index}, {"label", seg.label}, {"robot", target.name()}};
      if (demo.size() < 4) {
        on_all = false;
        entry["ok"] = false;
        entry["failures"] = {"too short: fewer than 4 samples"};
        ++st.reasons["too short"];
      } else {
        learn::EmbodimentOptions eo;
        eo.cma.seed = o.seed;
        eo.free_offset = o.free.find("offset") != std::string::npos;
        eo.free_rotation = o.free.find("rotation") != std::string::npos;
        eo.free_scale = o.free.find("scale") != std::string::npos;
        const double cpu0 = threadCpuSeconds();
        const auto res = learn::embodyTrajectory(demo, target, eo);
        const double cpu_ms = 1000.0 * (threadCpuSeconds() - cpu0);
        st.mapping_cpu_ms.push_back(cpu_ms);
        entry["mapping_cpu_ms"] = cpu_ms;
        st.seconds += res.total_s;
        st.mapping_ms.push_back(1000.0 * res.total_s);
        on_all = on_all && res.ok();
        entry["ok"] = res.ok();
        entry["failures"] = res.failures;
        entry["mapping_ms"] = 1000.0 * res.total_s;
        entry["offset_m"] = {res.parameters.offset_m.x(), res.parameters.offset_m.y(),
                             res.parameters.offset_m.z()};
        if (o.plot) {
          learn::WorkspacePath wp;
          wp.transferred = res.ok();
          wp.path_m = res.ok() ? res.achieved_m : learn::positions(res.mapped);
          st.paths.push_back(std::move(wp));
        }
        if (res.ok()) {
          ++st.transferred;
          // DMP of the joint trajectory, rolled out at the demonstration's
          // rate; the tool path it gives against the mapped demonstration.
          const learn::Dmp dmp =
              learn::imitateDmp(res.mapped.t_s, res.q_rad, {}, target.joint_names);
          learn::DmpRolloutOptions ro;
          ro.dt_s = (res.mapped.t_s.back() - res.mapped.t_s.front()) /
                    static_cast<double>(res.mapped.t_s.size() - 1);
          const auto roll = learn::rolloutDmp(dmp, ro);
          Eigen::MatrixXd tool(roll.y.rows(), 3);
          for (Eigen::Index i = 0; i < roll.y.rows(); ++i) {
            const skillsynth::host::kinematics::JointVector q = roll.y.row(i).transpose();
            tool.row(i) = target.kinematics.chain.forward(q).translation().transpose();
          }
          // Against the demonstration as the map places it in the robot's
          // frame (before smoothing): what the robot would execute (the DMP)
          // and what the mapping gave (the smoothed joint trajectory's tool).
          const Eigen::MatrixXd placed =
              learn::positions(learn::applyEmbodimentMap(demo, res.parameters));
          const double avg = learn::dynamicTimeWarping(tool, placed).average_distance;
          const double avg_mapping =
              learn::dynamicTimeWarping(res.achieved_m, placed).average_distance;
          entry["average_dtw_m"] = avg;
          entry["average_dtw_mapping_m"] = avg_mapping;
          st.dtw_sum += avg;
          st.dtw_mapping_sum += avg_mapping;
          ++st.dtw_count;
          const std::string base = seg.run + "_" + std::to_string(seg.index) + "_" + target.name();
          host::Recording rec;
          rec.comments.push_back("skillsynth learn: " + seg.run + " segment " +
                                 std::to_string(seg.index) + " (" + seg.label + ") on " +
                                 target.name());
          for (const auto& n : target.joint_names) {
            rec.columns.push_back(host::columnName(n, host::AngleUnit::kRad));
          }
          rec.t_s = res.mapped.t_s;
          rec.values = res.q_rad;
          host::writeRecording((fs::path(o.output) / (base + "_joints.csv")).string(), rec);
          base::writeFileAtomically((fs::path(o.output) / (base + "_dmp.json")).string(),
                                    learn::dmpToJson(dmp));
        } else {
          // Each reason counted once per segment (a segment with three joints
          // too fast is one velocity failure).
          std::set<std::string> kinds;
          for (const auto& f : res.failures) {
            kinds.insert(f.substr(0, f.find(':')));
          }
          for (const auto& k : kinds) {
            ++st.reasons[k];
          }
          if (kinds == std::set<std::string>{"velocity"}) {
            // How much slower the DMP would have to run to stay within the
            // limits (velocity scales with 1 / time): reported, not applied.
            double scale = 1.0;
            for (int j = 0; j < target.dof(); ++j) {
              scale = std::max(scale, res.max_velocity_rad_s[j] / target.velocity_max_rad_s[j]);
            }
            entry["time_scale_needed"] = scale;
            st.time_scales.push_back(scale);
          }
        }
      }
      per_segment.push_back(entry);
      progressBar(++done, total);
    }
    transferred_to_all += on_all ? 1 : 0;
  }
  const auto median = [](std::vector<double> v) {
    if (v.empty()) {
      return 0.0;
    }
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size() / 2;
    return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
  };
  std::vector<std::string> plots;
  if (o.plot) {
    for (std::size_t r = 0; r < targets.size(); ++r) {
      const auto& st = stats[r];
      const std::string png =
          (fs::path(o.output) / (targets[r].name() + "_workspace.png")).string();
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
  }
  nlohmann::json report;
  report["directory"] = o.dir;
  report["segmentation"] = "manual";
  report["segments"] = segments.size();
  report["cma_seed"] = o.seed;
  report["free_parameters"] = o.free;
  report["transferred_to_all_robots"] = transferred_to_all;
  report["plots"] = plots;
  report["robots"] = nlohmann::json::object();
  bool all = true;
  for (std::size_t r = 0; r < targets.size(); ++r) {
    const auto& st = stats[r];
    all = all && st.transferred == st.total;
    report["robots"][targets[r].name()] = {
        {"transferred", st.transferred},
        {"total", st.total},
        {"failure_reasons", st.reasons},
        {"mean_average_dtw_m",
         st.dtw_count > 0 ? nlohmann::json(st.dtw_sum / st.dtw_count) : nlohmann::json(nullptr)},
        {"mean_average_dtw_mapping_m", st.dtw_count > 0
                                           ? nlohmann::json(st.dtw_mapping_sum / st.dtw_count)
                                           : nlohmann::json(nullptr)},
        {"mapping_s_total", st.seconds},
        {"mapping_ms_median", median(st.mapping_ms)},
        {"mapping_cpu_ms_median", median(st.mapping_cpu_ms)},
        {"mapping_cpu_ms_mean",
         st.mapping_cpu_ms.empty()
             ? 0.0
             : std::accumulate(st.mapping_cpu_ms.begin(), st.mapping_cpu_ms.end(), 0.0) /
                   static_cast<double>(st.mapping_cpu_ms.size())},
        {"velocity_only_failures",
         {{"count", st.time_scales.size()},
          {"time_scale_needed_median", median(st.time_scales)},
          {"within_time_scale_1_5", std::count_if(st.time_scales.begin(), st.time_scales.end(),
                                                  [](double v) { return v <= 1.5; })}}},
        {"mapping_ms_mean", st.mapping_ms.empty()
                                ? 0.0
                                : 1000.0 * st.seconds / static_cast<double>(st.mapping_ms.size())},
        {"mapping_ms_max",
         st.mapping_ms.empty() ? 0.0
                               : *std::max_element(st.mapping_ms.begin(), st.mapping_ms.end())}};
  }
  report["per_segment"] = per_segment;
  base::writeFileAtomically((fs::path(o.output) / "report.json").string(), report.dump(2) + "\n");
  if (o.json) {
    nlohmann::json brief = report;
    brief.erase("per_segment");
    std::cout << brief.dump() << "\n";
  } else {
    std::cout << "learn: " << segments.size() << " segments, report in "
              << (fs::path(o.output) / "report.json").string() << "; transferred to all "
              << targets.size() << " robots: " << transferred_to_all << "\n";
    for (std::size_t r = 0; r < targets.size(); ++r) {
      const auto& st = stats[r];
      char line[200];
      std::snprintf(line, sizeof line,
                    "  %-8s transferred %d / %d, mean average DTW %.2f mm, mapping %.1f ms "
                    "median (CPU %.1f ms, %.1f s wall in all)\n",
                    targets[r].name().c_str(), st.transferred, st.total,
                    st.dtw_count > 0 ? 1000.0 * st.dtw_sum / st.dtw_count : 0.0,
                    median(st.mapping_ms), median(st.mapping_cpu_ms), st.seconds);
      std::cout << line;
      for (const auto& [reason, count] : st.reasons) {
        std::cout << "    " << reason << ": " << count << " segments\n";
      }
      if (!st.time_scales.empty()) {
        std::snprintf(line, sizeof line,
                      "    velocity alone: %zu segments, %.2f times slower would do (median)\n",
                      st.time_scales.size(), median(st.time_scales));
        std::cout << line;
      }
    }
  }
  return all ? kExitOk : kExitFailed;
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
