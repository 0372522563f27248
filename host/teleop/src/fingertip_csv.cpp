// readFingertipCsv (marker_take.hpp): the CSV of fingertip positions, read in
// the order its checks name the input: the header's layout, then each row's
// cells, time and frame number, then the take's rate.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <fstream>
#include <istream>
#include <sstream>
#include <string>
#include <vector>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/teleop/marker_take.hpp"

namespace skillsynth::host::teleop {
namespace {

std::vector<std::string> splitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) {
      cell.pop_back();
    }
    while (!cell.empty() && cell.front() == ' ') {
      cell.erase(cell.begin());
    }
    cells.push_back(cell);
  }
  if (!line.empty() && line.back() == ',') {
    cells.emplace_back();
  }
  return cells;
}

/// The next line that is neither empty nor a `#` comment; `line_no` counts
/// every line read, so at the end it is the file's last line.
bool nextDataLine(std::istream& in, std::string& line, std::size_t& line_no) {
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.front() != '#') {
      return true;
    }
  }
  return false;
}

/// The header: `t`, optionally `frame`, then three columns per marker.
struct CsvHeader {
  std::vector<std::string> columns;
  std::size_t line = 0;
  bool has_frame = false;
  std::size_t first = 1;  ///< index of the first position column
};

CsvHeader readHeader(std::istream& in, const std::string& path, std::size_t& line_no) {
  CsvHeader h;
  std::string line;
  if (nextDataLine(in, line, line_no)) {
    h.columns = splitCells(line);
  }
  if (h.columns.empty() || h.columns[0] != "t") {
    throw InputError(locate(path, line_no,
                            "header: expected t first, then NAME_x_mm,NAME_y_mm,"
                            "NAME_z_mm per marker"));
  }
  h.line = line_no;
  h.has_frame = h.columns.size() > 1 && h.columns[1] == "frame";
  h.first = h.has_frame ? 2 : 1;
  if (h.columns.size() <= h.first || (h.columns.size() - h.first) % 3 != 0) {
    throw InputError(locate(path, h.line,
                            "header: " + std::to_string(h.columns.size() - h.first) +
                                " position columns, expected three (x, y, z) per marker"));
  }
  return h;
}

/// The markers' names, in column order (their ids); throws naming the first
/// column that breaks NAME_x_mm, NAME_y_mm, NAME_z_mm.
std::vector<std::string> markerNamesOf(const CsvHeader& h, const std::string& path) {
  std::vector<std::string> names;
  const std::vector<std::string>& header = h.columns;
  for (std::size_t c = h.first; c < header.size(); c += 3) {
    const std::string& x = header[c];
    if (!x.ends_with("_x_mm") || x.size() == 5) {
      throw InputError(locate(
          path, h.line, "column " + std::to_string(c + 1) + " ('" + x + "'): expected NAME_x_mm"));
    }
    const std::string name = x.substr(0, x.size() - 5);
    for (int k = 1; k < 3; ++k) {
      const std::string want = name + (k == 1 ? "_y_mm" : "_z_mm");
      if (header[c + static_cast<std::size_t>(k)] != want) {
        throw InputError(locate(path, h.line,
                                "column " + std::to_string(c + 1 + static_cast<std::size_t>(k)) +
                                    " ('" + header[c + static_cast<std::size_t>(k)] +
                                    "'): expected " + want));
      }
    }
    names.push_back(name);
  }
  return names;
}

/// One row's cells as numbers; an empty or `nan` position is a marker the
/// cameras lost (NaN), any other cell that is not wholly a finite number is
/// refused.
std::vector<double> parseRow(const std::vector<std::string>& cells, const CsvHeader& h,
                             const std::string& path, std::size_t line_no) {
  if (cells.size() != h.columns.size()) {
    throw InputError(locate(path, line_no,
                            std::to_string(cells.size()) + " cells, the header has " +
                                std::to_string(h.columns.size())));
  }
  std::vector<double> row;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const std::string& v = cells[c];
    if (c >= h.first && (v.empty() || v == "nan" || v == "NaN")) {
      row.push_back(NAN);  // lost by the cameras
      continue;
    }
    std::size_t used = 0;
    double d = 0.0;
    try {
      d = std::stod(v, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != v.size() || v.empty() || !std::isfinite(d)) {
      throw InputError(locate(path, line_no,
                              "column " + std::to_string(c + 1) + " ('" + h.columns[c] +
                                  "'): not a number: '" + v + "'"));
    }
    row.push_back(d);
  }
  return row;
}

/// The row's time and frame number appended to `take`, each refused unless
/// it follows the previous row's; without a frame column, frames 1, 2, ...
void appendTimeAndFrame(MarkerTake& take, const std::vector<double>& row, bool has_frame,
                        const std::string& path, std::size_t line_no) {
  const double t = row[0];
  if (!take.t_s.empty() && t <= take.t_s.back()) {
    throw InputError(locate(path, line_no, "column 1 ('t'): time does not increase"));
  }
  take.t_s.push_back(t);
  if (has_frame) {
    if (row[1] < 0 || row[1] != std::floor(row[1]) ||
        (!take.frames.empty() && row[1] <= take.frames.back())) {
      throw InputError(locate(path, line_no, "column 2 ('frame'): not an increasing frame number"));
    }
    take.frames.push_back(static_cast<std::uint32_t>(row[1]));
  } else {
    take.frames.push_back(static_cast<std::uint32_t>(take.frames.size() + 1));
  }
}

Eigen::MatrixXd positionMatrix(const std::vector<std::vector<double>>& rows, std::size_t columns) {
  Eigen::MatrixXd xyz_mm(static_cast<Eigen::Index>(rows.size()),
                         static_cast<Eigen::Index>(columns));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t c = 0; c < rows[i].size(); ++c) {
      xyz_mm(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)) = rows[i][c];
    }
  }
  return xyz_mm;
}

/// 1 / the median interval: a dropped frame or a late timestamp does not
/// move it, where the mean would.
double medianRateHz(const std::vector<double>& t_s) {
  std::vector<double> dt;
  for (std::size_t i = 1; i < t_s.size(); ++i) {
    dt.push_back(t_s[i] - t_s[i - 1]);
  }
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  return 1.0 / dt[dt.size() / 2];
}

}  // namespace

MarkerTake readFingertipCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw InputError(locate(path, 0, "cannot open"));
  }
  MarkerTake take;
  take.source = path;
  std::size_t line_no = 0;
  const CsvHeader header = readHeader(in, path, line_no);
  take.names = markerNamesOf(header, path);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (nextDataLine(in, line, line_no)) {
    const std::vector<double> row = parseRow(splitCells(line), header, path, line_no);
    appendTimeAndFrame(take, row, header.has_frame, path, line_no);
    rows.push_back(
        std::vector<double>(row.begin() + static_cast<std::ptrdiff_t>(header.first), row.end()));
  }
  if (rows.size() < 2) {
    throw InputError(locate(path, line_no, "fewer than two samples"));
  }
  take.xyz_mm = positionMatrix(rows, 3 * take.names.size());
  take.frequency_hz = medianRateHz(take.t_s);
  return take;
}

}  // namespace skillsynth::host::teleop
