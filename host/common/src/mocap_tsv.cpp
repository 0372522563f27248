#include "skillsynth/host/mocap_tsv.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "skillsynth/host/input_error.hpp"

namespace skillsynth::host {
namespace {

std::vector<std::string> splitTabs(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::stringstream ss(line);
  while (std::getline(ss, field, '\t')) {
    if (!field.empty() && field.back() == '\r') {
      field.pop_back();
    }
    out.push_back(field);
  }
  return out;
}

double parseNumber(const std::string& text, const std::string& file, std::size_t line) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size()) {
      return v;
    }
  } catch (const std::exception&) {
  }
  throw InputError(locate(file, line, "'" + text + "' is not a number"));
}

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

// QTM writes `null` (or leaves the field empty) for a marker it lost.
bool isMissingField(const std::string& text) {
  return text.empty() || text == "null";
}

/// One line of the file's header part: FREQUENCY and MARKER_NAMES are kept
/// in `rec`, other lines QTM writes are passed over. True at the `Frame Time
/// X Y Z ...` column header, which ends the header part.
bool readHeaderLine(const std::vector<std::string>& fields, MocapRecording& rec,
                    const std::string& path, std::size_t number) {
  if (fields.front() == "FREQUENCY" && fields.size() > 1) {
    rec.frequency_hz = parseNumber(fields[1], path, number);
  } else if (fields.front() == "MARKER_NAMES") {
    rec.markers.assign(fields.begin() + 1, fields.end());
  } else if (fields.front() == "Frame") {
    if (rec.markers.empty()) {
      throw InputError(locate(path, number, "column header before MARKER_NAMES"));
    }
    if (fields.size() != 2 + 3 * rec.markers.size()) {
      throw InputError(locate(path, number, "expected Frame, Time and X Y Z per marker"));
    }
    return true;
  }
  return false;
}

/// One sample: Frame, Time, then X, Y, Z (mm) per marker, NaN for a marker
/// lost (all three fields missing, or an older export's exact 0, 0, 0).
std::vector<double> parseSample(const std::vector<std::string>& fields,
                                const std::vector<std::string>& markers, const std::string& path,
                                std::size_t number) {
  if (fields.size() != 2 + 3 * markers.size()) {
    throw InputError(locate(path, number,
                            "expected " + std::to_string(2 + 3 * markers.size()) + " fields, got " +
                                std::to_string(fields.size())));
  }
  std::vector<double> row(fields.size());
  for (std::size_t i = 0; i < 2; ++i) {
    row[i] = parseNumber(fields[i], path, number);
  }
  for (std::size_t m = 0; m < markers.size(); ++m) {
    const std::size_t c = 2 + 3 * m;
    const int absent = static_cast<int>(isMissingField(fields[c])) +
                       static_cast<int>(isMissingField(fields[c + 1])) +
                       static_cast<int>(isMissingField(fields[c + 2]));
    if (absent != 0 && absent != 3) {
      throw InputError(
          locate(path, number, "marker '" + markers[m] + "' has only some of X, Y, Z"));
    }
    for (std::size_t k = c; k < c + 3; ++k) {
      row[k] = absent == 3 ? kMissing : parseNumber(fields[k], path, number);
    }
    // Older QTM exports write an unseen marker as exactly 0, 0, 0.
    if (row[c] == 0.0 && row[c + 1] == 0.0 && row[c + 2] == 0.0) {
      row[c] = row[c + 1] = row[c + 2] = kMissing;
    }
  }
  return row;
}

/// The samples into `rec`: frames, times, positions in m and which markers
/// each sample lost.
void storeSamples(const std::vector<std::vector<double>>& rows, MocapRecording& rec) {
  const auto n = static_cast<Eigen::Index>(rows.size());
  rec.xyz_m.resize(n, static_cast<Eigen::Index>(3 * rec.markers.size()));
  rec.missing.resize(n, static_cast<Eigen::Index>(rec.markers.size()));
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& row = rows[static_cast<std::size_t>(i)];
    rec.frames.push_back(static_cast<int>(row[0]));
    rec.t_s.push_back(row[1]);
    for (Eigen::Index c = 0; c < rec.xyz_m.cols(); ++c) {
      rec.xyz_m(i, c) = row[static_cast<std::size_t>(c) + 2] / 1000.0;  // mm -> m
    }
    for (Eigen::Index m = 0; m < rec.missing.cols(); ++m) {
      rec.missing(i, m) = std::isnan(rec.xyz_m(i, 3 * m));
    }
  }
}

}  // namespace

int MocapRecording::marker(const std::string& name) const {
  for (std::size_t i = 0; i < markers.size(); ++i) {
    if (markers[i] == name) {
      return static_cast<int>(i);
    }
  }
  throw InputError(locate(source, 0, "no marker '" + name + "'"));
}

int MocapRecording::sampleOfFrame(int frame) const {
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i] == frame) {
      return static_cast<int>(i);
    }
  }
  throw InputError(locate(
      source, 0,
      "no frame " + std::to_string(frame) + " (frames " +
          (frames.empty() ? std::string("none")
                          : std::to_string(frames.front()) + ".." + std::to_string(frames.back())) +
          ")"));
}

MocapRecording readMocapTsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw InputError(locate(path, 0, "cannot open"));
  }
  MocapRecording rec;
  rec.source = path;
  std::string line;
  std::size_t number = 0;
  bool header_seen = false;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line == "\r") {
      continue;
    }
    const auto fields = splitTabs(line);
    if (!header_seen) {
      header_seen = readHeaderLine(fields, rec, path, number);
      continue;
    }
    std::vector<double> row = parseSample(fields, rec.markers, path, number);
    if (!rows.empty() && row[0] <= rows.back()[0]) {
      throw InputError(locate(path, number,
                              "Frame " + fields[0] + " does not follow frame " +
                                  std::to_string(static_cast<long>(rows.back()[0]))));
    }
    rows.push_back(std::move(row));
    rec.lines.push_back(number);
  }
  if (!header_seen) {
    throw InputError(locate(path, 0, "no 'Frame Time ...' header row"));
  }
  if (rows.empty()) {
    throw InputError(locate(path, 0, "no samples"));
  }
  storeSamples(rows, rec);
  return rec;
}

Eigen::MatrixXd markerTrack(const MocapRecording& rec, const std::string& name,
                            int max_gap_samples) {
  const int m = rec.marker(name);
  const Eigen::Index n = rec.xyz_m.rows();
  Eigen::MatrixXd out = rec.xyz_m.middleCols<3>(3 * static_cast<Eigen::Index>(m));
  for (Eigen::Index i = 0; i < n;) {
    if (!rec.missing(i, m)) {
      ++i;
      continue;
    }
    Eigen::Index end = i;
    while (end < n && rec.missing(end, m)) {
      ++end;
    }
    const Eigen::Index gap = end - i;
    const std::string where = "marker '" + name + "' missing for " + std::to_string(gap) +
                              " frame" + (gap == 1 ? "" : "s") + " from frame " +
                              std::to_string(rec.frames[static_cast<std::size_t>(i)]);
    if (i == 0 || end == n) {
      throw InputError(locate(
          rec.source, rec.lines[static_cast<std::size_t>(i)],
          where + (i == 0 ? " (at the start" : " (at the end") + ", nothing to interpolate from)"));
    }
    if (gap > max_gap_samples) {
      throw InputError(locate(rec.source, rec.lines[static_cast<std::size_t>(i)],
                              where + " (longer than the " + std::to_string(max_gap_samples) +
                                  " frames allowed to interpolate)"));
    }
    const Eigen::RowVector3d before = out.row(i - 1);
    const Eigen::RowVector3d after = out.row(end);
    for (Eigen::Index k = i; k < end; ++k) {
      const double f = static_cast<double>(k - i + 1) / static_cast<double>(gap + 1);
      out.row(k) = (1.0 - f) * before + f * after;
    }
    i = end;
  }
  return out;
}

}  // namespace skillsynth::host
