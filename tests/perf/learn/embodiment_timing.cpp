// Time per embodiment mapping per robot: every manually segmented movement of
// tests/data/pick_and_place_mocap/subject1_run1.tsv (the tool in the
// description's fixed orientation, as `learn`; the paper's weights, offset
// free) mapped onto UR5, UR10 and iiwa7.
//
//   embodiment_timing [--segments N] [--json]     (run from the source tree)
//
// Prints, per robot, the median and largest wall time of one mapping, the
// median CPU time of the thread (the machine is shared), the CMA-ES
// evaluations and how many segments passed every check.

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "skillsynth/host/learn/embodiment.hpp"
#include "skillsynth/host/learn/hand_pose_trajectory.hpp"

namespace host = skillsynth::host;
namespace learn = skillsynth::host::learn;

namespace {
double threadCpuSeconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

int main(int argc, char** argv) {
  int max_segments = 1000;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--segments") == 0 && i + 1 < argc) {
      max_segments = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--json") == 0) {
      json = true;
    } else {
      std::cerr << "usage: embodiment_timing [--segments N] [--json]\n";
      return 2;
    }
  }
  const char* src = std::getenv("SKILLSYNTH_SOURCE_DIR");
  const std::string root = src != nullptr ? src : ".";
  const std::string data = root + "/tests/data/pick_and_place_mocap/subject1_run1";
  const auto rec = host::readMocapTsv(data + ".tsv");
  std::ifstream seg_file(data + "_manually_segmented.json");
  const auto segments = nlohmann::json::parse(seg_file);
  nlohmann::json out;
  if (!json) {
    std::printf("%-7s %9s %11s %11s %15s %12s %8s\n", "robot", "segments", "median_ms", "max_ms",
                "cpu_median_ms", "evaluations", "passed");
  }
  for (const char* robot : {"ur5", "ur10", "iiwa7"}) {
    const auto target = learn::loadEmbodimentTarget(root + "/config/" + robot + ".yaml");
    std::vector<double> ms;
    std::vector<double> cpu_ms;
    long evaluations = 0;
    int passed = 0;
    int count = 0;
    for (const auto& s : segments) {
      if (count >= max_segments) {
        break;
      }
      ++count;
      auto demo =
          learn::handPoseTrajectory(rec, s["start index"].get<int>(), s["end index"].get<int>());
      for (auto& p : demo.poses) {
        p.linear() = skillsynth::host::kinematics::rotationFromVector(target.tool_rotvec_rad);
      }
      const double cpu0 = threadCpuSeconds();
      const auto r = learn::embodyTrajectory(demo, target);
      cpu_ms.push_back(1000.0 * (threadCpuSeconds() - cpu0));
      ms.push_back(1000.0 * r.total_s);
      evaluations += r.evaluations;
      passed += r.ok() ? 1 : 0;
    }
    std::sort(ms.begin(), ms.end());
    std::sort(cpu_ms.begin(), cpu_ms.end());
    const double cpu_median = cpu_ms.empty() ? 0.0 : cpu_ms[cpu_ms.size() / 2];
    const double median = ms.empty() ? 0.0 : ms[ms.size() / 2];
    const double worst = ms.empty() ? 0.0 : ms.back();
    out[robot] = {{"segments", count},           {"median_ms", median},        {"max_ms", worst},
                  {"cpu_median_ms", cpu_median}, {"evaluations", evaluations}, {"passed", passed}};
    if (!json) {
      std::printf("%-7s %9d %11.1f %11.1f %15.1f %12ld %8d\n", robot, count, median, worst,
                  cpu_median, evaluations, passed);
    }
  }
  if (json) {
    std::cout << out.dump() << "\n";
  }
  return 0;
}
