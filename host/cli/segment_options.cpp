#include "segment_options.hpp"

#include <cstddef>
#include <string>

#include "progress_bar.hpp"
#include "skillsynth/host/input_error.hpp"

namespace skillsynth::cli {

namespace learn = host::learn;

void checkSegmentOutputs(const SegmentCliOptions& o) {
  if ((!o.output.empty() || !o.plot.empty()) && o.files.size() != 1) {
    throw host::InputError("-o and --plot take one FILE.tsv (got " +
                           std::to_string(o.files.size()) + ")");
  }
}

learn::SegmentationOptions segmentationOptions(const SegmentCliOptions& o) {
  learn::SegmentationOptions so;
  so.method = learn::parseSegmentationMethod(o.method);
  so.vmci.seed = o.seed;
  so.minima.fraction_of_peak = o.fraction;
  so.minima.min_duration_s = o.min_duration_s;
  if (!o.quiet && so.method == learn::SegmentationMethod::kVmci) {
    so.vmci.progress = [](int done, int total) {
      if (done % 10 == 0 || done == total) {
        progressBar(static_cast<std::size_t>(done), static_cast<std::size_t>(total));
      }
    };
  }
  return so;
}

learn::DemonstrationOptions demonstrationOptions(const SegmentCliOptions& o) {
  learn::DemonstrationOptions dopt;
  dopt.marker = o.marker;
  dopt.step = o.step;
  dopt.max_gap_samples = o.max_gap;
  return dopt;
}

}  // namespace skillsynth::cli
