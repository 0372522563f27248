#include "skillsynth/host/recording.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/host/input_error.hpp"

namespace skillsynth::host {

namespace {

constexpr std::string_view kDegSuffix = "_deg";
constexpr std::string_view kRadSuffix = "_rad";
constexpr double kRadPerDeg = std::numbers::pi / 180.0;

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) {
    return {};
  }
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::vector<std::string_view> splitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) {
      return fields;
    }
    start = comma + 1;
  }
}

// A control character in a name cannot be written back (a carriage return
// ends the line for other readers) nor shown in a message.
bool hasControlCharacter(std::string_view s) {
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      return true;
    }
  }
  return false;
}

bool endsWith(std::string_view s, std::string_view suffix) {
  return s.size() > suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

double parseNumber(std::string_view field, const std::string& name, std::size_t line,
                   const std::string& column) {
  double value = 0.0;
  // from_chars does not take a leading '+'; accept it as other CSV writers emit it.
  std::string_view digits = field;
  if (!digits.empty() && digits.front() == '+') {
    digits.remove_prefix(1);
  }
  const auto* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(digits.data(), end, value);
  if (field.empty() || ec == std::errc::invalid_argument || ptr != end) {
    throw InputError(locate(
        name, line, "column '" + column + "': '" + std::string(field) + "' is not a number"));
  }
  if (ec == std::errc::result_out_of_range || !std::isfinite(value)) {
    throw InputError(
        locate(name, line, "column '" + column + "': '" + std::string(field) + "' is not finite"));
  }
  return value;
}

void appendNumber(std::string& out, double value) {
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, value);
  if (ec != std::errc{}) {
    throw std::runtime_error("cannot format a number");
  }
  out.append(buf, ptr);
}

}  // namespace

bool hasAngleSuffix(std::string_view column) {
  return endsWith(column, kDegSuffix) || endsWith(column, kRadSuffix);
}

AngleUnit columnUnit(std::string_view column) {
  if (endsWith(column, kDegSuffix)) {
    return AngleUnit::kDeg;
  }
  if (endsWith(column, kRadSuffix)) {
    return AngleUnit::kRad;
  }
  throw std::invalid_argument("column '" + std::string(column) + "' does not end in _deg or _rad");
}

std::string jointName(std::string_view column) {
  (void)columnUnit(column);  // throws without a suffix
  return std::string(column.substr(0, column.size() - kDegSuffix.size()));
}

std::string columnName(std::string_view joint, AngleUnit unit) {
  return std::string(joint) + std::string(unit == AngleUnit::kDeg ? kDegSuffix : kRadSuffix);
}

double toRad(double value, AngleUnit unit) {
  return unit == AngleUnit::kDeg ? value * kRadPerDeg : value;
}

double fromRad(double value_rad, AngleUnit unit) {
  return unit == AngleUnit::kDeg ? value_rad / kRadPerDeg : value_rad;
}

Eigen::MatrixXd valuesRad(const Recording& rec) {
  Eigen::MatrixXd out = rec.values;
  for (Eigen::Index j = 0; j < out.cols(); ++j) {
    if (columnUnit(rec.columns.at(j)) == AngleUnit::kDeg) {
      out.col(j) *= kRadPerDeg;
    }
  }
  return out;
}

void setValuesFromRad(Recording& rec, const Eigen::MatrixXd& values_rad) {
  if (static_cast<std::size_t>(values_rad.cols()) != rec.columns.size()) {
    throw std::invalid_argument("setValuesFromRad: " + std::to_string(values_rad.cols()) +
                                " columns for " + std::to_string(rec.columns.size()) + " joints");
  }
  rec.values = values_rad;
  for (Eigen::Index j = 0; j < rec.values.cols(); ++j) {
    if (columnUnit(rec.columns[j]) == AngleUnit::kDeg) {
      rec.values.col(j) /= kRadPerDeg;
    }
  }
}

namespace {

/// A `#` line's text, without the `#` and one space after it.
std::string_view commentOf(std::string_view text) {
  std::string_view comment = text.substr(1);
  if (!comment.empty() && comment.front() == ' ') {
    comment.remove_prefix(1);
  }
  return comment;
}

/// The header's joint columns: `t` first, then at least one name ending in
/// _deg or _rad, printable, each joint once (a column twice, or the same
/// joint in two units, is ambiguous).
std::vector<std::string> headerColumns(const std::vector<std::string_view>& fields,
                                       const std::string& name, std::size_t line_no) {
  if (fields.front() != "t") {
    throw InputError(locate(name, line_no,
                            "header: the first column must be 't' (time in seconds), not '" +
                                std::string(fields.front()) + "'"));
  }
  if (fields.size() < 2) {
    throw InputError(locate(name, line_no, "header: no joint column after 't'"));
  }
  std::vector<std::string> columns;
  for (std::size_t k = 1; k < fields.size(); ++k) {
    if (!hasAngleSuffix(fields[k])) {
      throw InputError(locate(name, line_no,
                              "header: column " + std::to_string(k + 1) + " '" +
                                  std::string(fields[k]) +
                                  "' must be a joint name ending in _deg or _rad"));
    }
    if (hasControlCharacter(fields[k])) {
      throw InputError(locate(
          name, line_no,
          "header: column " + std::to_string(k + 1) + " has a control character in its name"));
    }
    columns.emplace_back(fields[k]);
  }
  std::set<std::string> joints;
  for (const auto& c : columns) {
    if (!joints.insert(jointName(c)).second) {
      throw InputError(locate(name, line_no, "header: joint '" + jointName(c) + "' appears twice"));
    }
  }
  return columns;
}

/// One sample row appended: its time (after the previous sample's) and line
/// to `rec`, its values (row-major) to `flat`.
void appendSample(const std::vector<std::string_view>& fields, const std::string& name,
                  std::size_t line_no, Recording& rec, std::vector<double>& flat) {
  if (fields.size() != rec.columns.size() + 1) {
    throw InputError(locate(name, line_no,
                            "expected " + std::to_string(rec.columns.size() + 1) +
                                " columns (t and " + std::to_string(rec.columns.size()) +
                                " joints), found " + std::to_string(fields.size())));
  }
  const double t = parseNumber(fields[0], name, line_no, "t");
  if (!rec.t_s.empty() && !(t > rec.t_s.back())) {
    std::ostringstream msg;
    msg.precision(17);
    msg << "time " << t << " s is not after the previous sample's " << rec.t_s.back() << " s";
    throw InputError(locate(name, line_no, msg.str()));
  }
  rec.t_s.push_back(t);
  rec.sample_lines.push_back(line_no);
  for (std::size_t k = 1; k < fields.size(); ++k) {
    flat.push_back(parseNumber(fields[k], name, line_no, rec.columns[k - 1]));
  }
}

}  // namespace

Recording parseRecording(std::istream& in, const std::string& name) {
  Recording rec;
  std::vector<double> flat;
  bool have_header = false;
  std::size_t line_no = 0;
  std::string line;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string_view text = trim(line);
    if (text.empty()) {
      continue;
    }
    if (text.front() == '#') {
      rec.comments.emplace_back(commentOf(text));
      continue;
    }
    const auto fields = splitFields(text);
    if (!have_header) {
      rec.columns = headerColumns(fields, name, line_no);
      have_header = true;
      continue;
    }
    appendSample(fields, name, line_no, rec, flat);
  }
  if (in.bad()) {
    throw InputError(locate(name, 0, "read error"));
  }
  if (!have_header) {
    throw InputError(locate(name, 0, "empty: no header row 't,<joint>_deg|_rad,...'"));
  }
  if (rec.t_s.empty()) {
    throw InputError(locate(name, 0, "no samples after the header"));
  }
  const auto rows = static_cast<Eigen::Index>(rec.t_s.size());
  const auto cols = static_cast<Eigen::Index>(rec.columns.size());
  rec.values =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          flat.data(), rows, cols);
  return rec;
}

Recording readRecording(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw InputError(locate(path, 0, "cannot open"));
  }
  return parseRecording(in, path);
}

std::string formatRecording(const Recording& rec) {
  const auto rows = static_cast<Eigen::Index>(rec.t_s.size());
  if (rec.columns.empty()) {
    throw std::invalid_argument("recording without joint columns");
  }
  if (rec.values.rows() != rows ||
      rec.values.cols() != static_cast<Eigen::Index>(rec.columns.size())) {
    throw std::invalid_argument("recording values are " + std::to_string(rec.values.rows()) +
                                " x " + std::to_string(rec.values.cols()) + ", expected " +
                                std::to_string(rows) + " x " + std::to_string(rec.columns.size()));
  }
  for (const auto& c : rec.columns) {
    if (!hasAngleSuffix(c) || c.find(',') != std::string::npos || hasControlCharacter(c)) {
      throw std::invalid_argument("bad column name '" + c + "'");
    }
  }
  std::string out;
  out.reserve(static_cast<std::size_t>(rows) * rec.columns.size() * 12 + 256);
  for (const auto& comment : rec.comments) {
    // A comment with a line break would turn its tail into data; keep each line a comment.
    std::string_view rest = comment;
    while (true) {
      const auto nl = rest.find('\n');
      out += "# ";
      out.append(rest.substr(0, nl));
      out += '\n';
      if (nl == std::string_view::npos) {
        break;
      }
      rest.remove_prefix(nl + 1);
    }
  }
  out += 't';
  for (const auto& c : rec.columns) {
    out += ',';
    out += c;
  }
  out += '\n';
  for (Eigen::Index i = 0; i < rows; ++i) {
    appendNumber(out, rec.t_s[i]);
    for (Eigen::Index j = 0; j < rec.values.cols(); ++j) {
      out += ',';
      appendNumber(out, rec.values(i, j));
    }
    out += '\n';
  }
  return out;
}

void writeRecording(const std::string& path, const Recording& rec) {
  base::writeFileAtomically(path, formatRecording(rec));
}

}  // namespace skillsynth::host
