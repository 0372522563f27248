#include "skillsynth/host/learn/demonstration_segmentation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/learn/vmci_preprocessing.hpp"

namespace skillsynth::host::learn {

SegmentationMethod parseSegmentationMethod(const std::string& name) {
  if (name == "vmci") {
    return SegmentationMethod::kVmci;
  }
  if (name == "minima") {
    return SegmentationMethod::kSpeedMinima;
  }
  throw InputError("--method: expected vmci or minima, got '" + name + "'");
}

const char* segmentationMethodName(SegmentationMethod method) {
  return method == SegmentationMethod::kVmci ? "vmci" : "minima";
}

Segmentation segmentDemonstration(const Demonstration& d, const SegmentationOptions& o) {
  Segmentation s;
  s.method = o.method;
  const auto start = std::chrono::steady_clock::now();
  if (o.method == SegmentationMethod::kVmci) {
    const NormalizedData n = normalizeDifferences(d.position_m, d.speed_m_s);
    s.vmci = segmentVmci(n.position, n.speed, d.t_s, o.vmci);
    s.change_samples = s.vmci.change_points;
  } else {
    s.change_samples = speedMinimaChangePoints(d.speed_m_s, d.periodS(), o.minima);
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const int i : s.change_samples) {
    s.change_frames.push_back(d.frames[static_cast<std::size_t>(i)]);
  }
  return s;
}

std::vector<int> framesToSamples(const Demonstration& d, const std::vector<int>& frames) {
  std::vector<int> out;
  if (d.frames.size() < 2) {
    return out;
  }
  const double step = d.frames[1] - d.frames[0];
  const auto last = static_cast<int>(d.frames.size()) - 1;
  for (const int f : frames) {
    const auto i = static_cast<int>(std::lround((f - d.frames.front()) / step));
    out.push_back(std::clamp(i, 0, last));
  }
  return out;
}

}  // namespace skillsynth::host::learn
