#pragma once
// A demonstration cut into movements by vMCI or by the speed-minima
// baseline, with the borders both as sample indices of the demonstration and
// as the recording's Frame numbers (the manual segmentations' unit).
// Non-RT host code.

#include <string>
#include <vector>

#include "skillsynth/host/learn/demonstration.hpp"
#include "skillsynth/host/learn/speed_minima.hpp"
#include "skillsynth/host/learn/vmci.hpp"

namespace skillsynth::host::learn {

enum class SegmentationMethod { kVmci, kSpeedMinima };

/// "vmci" or "minima"; throws InputError for anything else.
[[nodiscard]] SegmentationMethod parseSegmentationMethod(const std::string& name);
[[nodiscard]] const char* segmentationMethodName(SegmentationMethod method);

struct SegmentationOptions {
  SegmentationMethod method = SegmentationMethod::kVmci;
  VmciOptions vmci;
  SpeedMinimaOptions minima;
};

struct Segmentation {
  SegmentationMethod method = SegmentationMethod::kVmci;
  std::vector<int> change_samples;  ///< ascending, first and last sample included
  std::vector<int> change_frames;   ///< the same borders as Frame numbers
  VmciResult vmci;                  ///< vMCI's statistics (empty for the baseline)
  double seconds = 0.0;             ///< wall time of the segmentation alone
};

/// vMCI on the normalised positions and speed (normalizeDifferences), or the
/// baseline on the speed in m/s.
[[nodiscard]] Segmentation segmentDemonstration(const Demonstration& demonstration,
                                                const SegmentationOptions& options = {});

/// Frame numbers as the nearest sample index of the demonstration (clamped to
/// its range): manual borders on the demonstration's grid.
[[nodiscard]] std::vector<int> framesToSamples(const Demonstration& demonstration,
                                               const std::vector<int>& frames);

}  // namespace skillsynth::host::learn
