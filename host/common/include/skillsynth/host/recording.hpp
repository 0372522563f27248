#pragma once
// The recording CSV shared by the whole host side (DESIGN.md, "Units and
// formats"): optional `#` comment lines, a header row `t` followed by joint
// names each ending in `_deg` or `_rad`, then one row per sample with the time
// in seconds and one angle per joint in that column's unit.
//
//   # recorded 2026-12-13, Gifu Hand, operator A
//   t,thumb_j1_deg,thumb_j2_deg,...
//   0,1.5,20.25,...
//   0.0333333333333333,1.5,20.5,...
//
// Non-RT only (allocates, does file I/O, throws).

#include <Eigen/Core>
#include <cstddef>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace skillsynth::host {

/// Unit of one joint column, given by its name's suffix.
enum class AngleUnit { kDeg, kRad };

/// One recording as stored in the file: columns keep their names and units, so
/// a tool that reads, transforms and writes a recording preserves both.
struct Recording {
  /// Comment lines, in file order, without the leading `#` and one following
  /// space (the writer puts them back as `# text`).
  std::vector<std::string> comments;
  /// Joint column names as in the header, with suffix (`index_prox_deg`); the
  /// time column `t` is not included.
  std::vector<std::string> columns;
  /// Sample times in seconds, strictly increasing.
  std::vector<double> t_s;
  /// Samples x joints, each column in its own unit (see `columns`).
  Eigen::MatrixXd values;
  /// File line (1-based) of each sample, for messages about a sample found
  /// after reading (a gap in time, an unreachable target); empty when the
  /// recording was not read from a file. The writer ignores it.
  std::vector<std::size_t> sample_lines;

  [[nodiscard]] std::size_t sampleCount() const { return t_s.size(); }
  [[nodiscard]] std::size_t jointCount() const { return columns.size(); }
};

/// True if `column` ends in `_deg` or `_rad` with a non-empty joint name before.
[[nodiscard]] bool hasAngleSuffix(std::string_view column);

/// Unit of a column from its suffix. Throws std::invalid_argument without one.
[[nodiscard]] AngleUnit columnUnit(std::string_view column);

/// Joint name without the unit suffix: `index_prox_deg` -> `index_prox`.
/// Throws std::invalid_argument without a suffix.
[[nodiscard]] std::string jointName(std::string_view column);

/// Column name for a joint in a unit: (`index_prox`, kDeg) -> `index_prox_deg`.
[[nodiscard]] std::string columnName(std::string_view joint, AngleUnit unit);

/// Value in `unit` converted to rad, and back.
[[nodiscard]] double toRad(double value, AngleUnit unit);
[[nodiscard]] double fromRad(double value_rad, AngleUnit unit);

/// All values in rad (samples x joints), whatever the columns' units.
[[nodiscard]] Eigen::MatrixXd valuesRad(const Recording& rec);

/// Sets `rec.values` from a matrix in rad, converting each column to the unit
/// its name carries. Throws std::invalid_argument if the column count differs.
void setValuesFromRad(Recording& rec, const Eigen::MatrixXd& values_rad);

/// Reads a recording. Throws InputError with "file:line: what" for a missing
/// or unreadable file, a bad header (first column not `t`, a joint name without
/// `_deg`/`_rad`, a duplicate name, no joint), a row with the wrong column
/// count, a non-numeric, NaN or infinite field, a time not greater than the
/// previous one, or a file without samples. Blank lines are ignored.
[[nodiscard]] Recording readRecording(const std::string& path);

/// Same as readRecording, from a stream; `name` is used in the messages.
[[nodiscard]] Recording parseRecording(std::istream& in, const std::string& name);

/// Writes a recording: the comments, the header, the rows with values printed
/// in the shortest form that reads back exactly. The file is written to a
/// temporary file in the same directory and renamed, so a reader never sees a
/// half-written file. Throws std::invalid_argument for an inconsistent
/// recording (sizes, names) and std::runtime_error when the file cannot be
/// written.
void writeRecording(const std::string& path, const Recording& rec);

/// The text writeRecording would write.
[[nodiscard]] std::string formatRecording(const Recording& rec);

}  // namespace skillsynth::host
