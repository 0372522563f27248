#pragma once
// A small reader for CSV files of named numeric columns (calibration pairs,
// IK targets): optional `#` comment lines and blank lines, a header row, then
// numbers. Bad input throws InputError naming file:line. Non-RT host code.

#include <Eigen/Core>
#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

namespace skillsynth::host::calib {

struct NumericCsv {
  std::vector<std::string> columns;  ///< header names, trimmed
  Eigen::MatrixXd values;            ///< rows x columns
  std::vector<std::size_t> lines;    ///< 1-based file line of each row
  std::string source;                ///< file name for messages

  /// Index of a column, or -1.
  [[nodiscard]] int find(const std::string& name) const;
  /// Index of a column; throws InputError naming the header line if absent.
  [[nodiscard]] int require(const std::string& name) const;
  std::size_t header_line = 0;
};

/// Reads a file. Throws InputError on a missing file, an empty or duplicate
/// column name, a row with the wrong field count, or a non-finite number.
[[nodiscard]] NumericCsv readNumericCsv(const std::string& path);
[[nodiscard]] NumericCsv parseNumericCsv(std::istream& in, const std::string& name);

}  // namespace skillsynth::host::calib
