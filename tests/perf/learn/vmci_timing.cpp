// Time of one vMCI segmentation (issue 14: at least 50x faster than the
// Python reference): every FILE.tsv given (default: the shipped
// tests/data/pick_and_place_mocap/subject1_run1.tsv), Hand top at 20 Hz as
// `skillsynth segment` does it, segmented --repetitions times.
//
//   vmci_timing [--repetitions N] [FILE.tsv...]     (run from the source tree)
//
// Prints per file the samples, the borders, and the least and median CPU
// time (CLOCK_PROCESS_CPUTIME_ID, robust to a loaded machine) and wall time
// of the segmentation alone (reading the file not included).

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "skillsynth/host/learn/demonstration.hpp"
#include "skillsynth/host/learn/vmci.hpp"
#include "skillsynth/host/learn/vmci_preprocessing.hpp"
#include "skillsynth/host/mocap_tsv.hpp"

namespace host = skillsynth::host;
namespace learn = skillsynth::host::learn;

namespace {

double cpuSeconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int repetitions = 5;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--repetitions") == 0 && i + 1 < argc) {
      repetitions = std::max(1, std::atoi(argv[++i]));
    } else if (argv[i][0] == '-') {
      std::fprintf(stderr, "usage: vmci_timing [--repetitions N] [FILE.tsv...]\n");
      return 2;
    } else {
      files.emplace_back(argv[i]);
    }
  }
  if (files.empty()) {
    const char* src = std::getenv("SKILLSYNTH_SOURCE_DIR");
    files.push_back(std::string(src != nullptr ? src : ".") +
                    "/tests/data/pick_and_place_mocap/subject1_run1.tsv");
  }
  std::printf("%-24s %7s %7s %11s %11s %11s\n", "file", "samples", "borders", "cpu_min_ms",
              "cpu_med_ms", "wall_med_ms");
  double total_cpu = 0.0;
  for (const auto& file : files) {
    const learn::Demonstration d = learn::makeDemonstration(host::readMocapTsv(file));
    std::vector<double> cpu;
    std::vector<double> wall;
    std::size_t borders = 0;
    for (int r = 0; r < repetitions; ++r) {
      const double c0 = cpuSeconds();
      const auto w0 = std::chrono::steady_clock::now();
      const learn::NormalizedData n = learn::normalizeDifferences(d.position_m, d.speed_m_s);
      borders = learn::segmentVmci(n.position, n.speed, d.t_s).change_points.size();
      wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count());
      cpu.push_back(cpuSeconds() - c0);
    }
    const double best = *std::min_element(cpu.begin(), cpu.end());
    total_cpu += best;
    const std::string name = file.substr(file.find_last_of('/') + 1);
    std::printf("%-24s %7ld %7zu %11.1f %11.1f %11.1f\n", name.c_str(), static_cast<long>(d.size()),
                borders, 1e3 * best, 1e3 * median(cpu), 1e3 * median(wall));
  }
  std::printf("total least CPU time: %.1f ms over %zu files\n", 1e3 * total_cpu, files.size());
  return 0;
}
