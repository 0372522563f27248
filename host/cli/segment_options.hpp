#pragma once
// `skillsynth segment`'s options (segment_command.cpp registers them) and
// what the learn library is asked from them: the demonstration to make of
// each file and how to cut it.

#include <string>
#include <vector>

#include "skillsynth/host/learn/demonstration.hpp"
#include "skillsynth/host/learn/demonstration_segmentation.hpp"

namespace skillsynth::cli {

/// +-3 samples at 20 Hz (issue 14's measure).
constexpr int kDefaultToleranceSamples = 3;

struct SegmentCliOptions {
  std::vector<std::string> files;
  std::string marker = "Hand top";
  std::string method = "vmci";
  std::string output;
  std::string plot;
  int step = host::learn::kDefaultDownsampleStep;
  int max_gap = 0;
  unsigned seed = 0;
  double fraction = host::learn::kDefaultMinimaFractionOfPeak;
  double min_duration_s = host::learn::kDefaultMinimaMinDurationS;
  bool score = false;
  int tolerance = kDefaultToleranceSamples;
  bool json = false;
  bool quiet = false;
};

/// -o and --plot each write one file's result, so they take one FILE. Throws
/// host::InputError with the count given otherwise.
void checkSegmentOutputs(const SegmentCliOptions& o);

/// --method and its parameters; vMCI, unless --quiet, draws its progress on
/// standard error. Throws host::InputError for an unknown --method.
[[nodiscard]] host::learn::SegmentationOptions segmentationOptions(const SegmentCliOptions& o);

/// --marker, --step and --max-gap.
[[nodiscard]] host::learn::DemonstrationOptions demonstrationOptions(const SegmentCliOptions& o);

}  // namespace skillsynth::cli
