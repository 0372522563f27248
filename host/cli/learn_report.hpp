#pragma once
// The tally of a `skillsynth learn` run per robot and what is made of it:
// report.json's figures (counts, failure reasons, DTW means, mapping times,
// the time scale velocity-only failures would need) and the summary lines.

#include <cstddef>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "learn_options.hpp"
#include "learn_transfer.hpp"

namespace skillsynth::cli {

/// Every segment's transfer onto one robot, added up.
struct RobotTally {
  std::string robot;
  int transferred = 0;
  int total = 0;
  std::map<std::string, int> reasons;  ///< segments failing for each reason
  double dtw_sum = 0.0;
  double dtw_mapping_sum = 0.0;
  int dtw_count = 0;
  double seconds = 0.0;  ///< wall time of all mappings
  std::vector<double> mapping_ms;
  std::vector<double> mapping_cpu_ms;
  std::vector<double> time_scales;                ///< of segments failing on velocity alone
  std::vector<host::learn::WorkspacePath> paths;  ///< for --plot

  void add(TransferOutcome outcome);
};

/// What a run gave: one tally per robot in --robots order, the rows of
/// report.json's per_segment, and how many segments reached every robot.
struct LearnResults {
  std::size_t segments = 0;
  std::vector<RobotTally> robots;
  nlohmann::json per_segment = nlohmann::json::array();
  int transferred_to_all = 0;

  /// True when every segment reached every robot (exit 0).
  [[nodiscard]] bool allTransferred() const;
};

/// `segment`'s row of report.json's per_segment for its transfer onto `robot`.
[[nodiscard]] nlohmann::json perSegmentRow(const LearnSegment& segment, const std::string& robot,
                                           const TransferOutcome& outcome);

/// The median of `v` (the mean of the middle two for an even count); 0 when empty.
[[nodiscard]] double medianOf(std::vector<double> v);

/// report.json's entry for one robot.
[[nodiscard]] nlohmann::json robotReportJson(const RobotTally& tally);

/// report.json: the run's options and figures, each robot's entry, the plots drawn.
[[nodiscard]] nlohmann::json learnReportJson(const LearnCliOptions& o, const LearnResults& results,
                                             const std::vector<std::string>& plots);

/// The human-readable summary (without --json) that names `report_path`.
void printLearnSummary(std::ostream& out, const LearnResults& results,
                       const std::string& report_path);

}  // namespace skillsynth::cli
