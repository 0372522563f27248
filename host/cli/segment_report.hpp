#pragma once
// What `skillsynth segment` makes of a file's segmentation: its JSON (as -o
// writes it and --json prints it), its score against the manual borders, its
// line of text, and the totals over several files.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "segment_options.hpp"
#include "skillsynth/host/learn/change_point_score.hpp"
#include "skillsynth/host/learn/demonstration.hpp"
#include "skillsynth/host/learn/demonstration_segmentation.hpp"

namespace skillsynth::cli {

/// Borders scored against the manual ones: all of them, and the interior
/// ones alone, since every method and the manual files share the first and
/// last sample, which flatter `all`.
struct SegmentScore {
  host::learn::ChangePointScore all;
  host::learn::ChangePointScore interior;

  SegmentScore& operator+=(const SegmentScore& other);
};

/// What a run over several files adds up (`score` only with --score).
struct SegmentTotals {
  double seconds = 0.0;
  SegmentScore score;
};

/// `detected` and `manual` as sample indices, both with the first and last
/// sample; a border matches within `tolerance` samples.
[[nodiscard]] SegmentScore scoreSegmentation(const std::vector<int>& detected,
                                             const std::vector<int>& manual, int tolerance);

/// The "score" object: the tolerance and both scores' counts, precision and recall.
[[nodiscard]] nlohmann::json segmentScoreJson(const SegmentScore& score, int tolerance);

/// One file's segmentation: the options it was made with, its borders as
/// samples and Frame numbers, the segments between them (start/end index in
/// Frame numbers, as the manual files and `classify --segments` have them).
[[nodiscard]] nlohmann::json segmentationJson(const std::string& file, const SegmentCliOptions& o,
                                              host::learn::SegmentationMethod method,
                                              const host::learn::Demonstration& demonstration,
                                              const host::learn::Segmentation& segmentation);

/// The file's line of text (method, segment count, borders, time) and, given
/// a `score`, the line comparing it with the manual borders.
void printSegmentation(std::ostream& out, const std::string& file,
                       host::learn::SegmentationMethod method,
                       const host::learn::Segmentation& segmentation, const SegmentScore* score,
                       int tolerance);

/// What --json prints: one file's object as it is; for several, their
/// objects under "runs" with the total time and (`scored`) the summed score.
[[nodiscard]] nlohmann::json segmentRunsJson(const nlohmann::json& runs,
                                             const SegmentTotals& totals, bool scored,
                                             int tolerance);

/// The closing line over `files` files: the total time and (`scored`) the
/// summed precision and recall.
void printSegmentTotals(std::ostream& out, std::size_t files, const SegmentTotals& totals,
                        bool scored);

}  // namespace skillsynth::cli
