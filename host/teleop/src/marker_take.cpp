#include "skillsynth/host/teleop/marker_take.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/mocap_tsv.hpp"

namespace skillsynth::host::teleop {

MarkerPacket MarkerTake::packetOf(std::size_t k) const {
  MarkerPacket p;
  p.frame = frames[k];
  const auto row = static_cast<Eigen::Index>(k);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto c = static_cast<Eigen::Index>(3 * i);
    p.markers.push_back({static_cast<std::uint32_t>(i + 1), static_cast<float>(xyz_mm(row, c)),
                         static_cast<float>(xyz_mm(row, c + 1)),
                         static_cast<float>(xyz_mm(row, c + 2))});
  }
  return p;
}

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

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

MarkerTake readFingertipCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw InputError(locate(path, 0, "cannot open"));
  }
  MarkerTake take;
  take.source = path;
  std::string line;
  std::size_t line_no = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line.front() == '#') {
      continue;
    }
    header = splitCells(line);
    break;
  }
  if (header.empty() || header[0] != "t") {
    throw InputError(locate(path, line_no,
                            "header: expected t first, then NAME_x_mm,NAME_y_mm,"
                            "NAME_z_mm per marker"));
  }
  const std::size_t header_line = line_no;
  const bool has_frame = header.size() > 1 && header[1] == "frame";
  const std::size_t first = has_frame ? 2 : 1;
  if (header.size() <= first || (header.size() - first) % 3 != 0) {
    throw InputError(locate(path, header_line,
                            "header: " + std::to_string(header.size() - first) +
                                " position columns, expected three (x, y, z) per marker"));
  }
  for (std::size_t c = first; c < header.size(); c += 3) {
    const std::string& x = header[c];
    if (!endsWith(x, "_x_mm") || x.size() == 5) {
      throw InputError(
          locate(path, header_line,
                 "column " + std::to_string(c + 1) + " ('" + x + "'): expected NAME_x_mm"));
    }
    const std::string name = x.substr(0, x.size() - 5);
    for (int k = 1; k < 3; ++k) {
      const std::string want = name + (k == 1 ? "_y_mm" : "_z_mm");
      if (header[c + static_cast<std::size_t>(k)] != want) {
        throw InputError(locate(path, header_line,
                                "column " + std::to_string(c + 1 + static_cast<std::size_t>(k)) +
                                    " ('" + header[c + static_cast<std::size_t>(k)] +
                                    "'): expected " + want));
      }
    }
    take.names.push_back(name);
  }
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line.front() == '#') {
      continue;
    }
    const std::vector<std::string> cells = splitCells(line);
    if (cells.size() != header.size()) {
      throw InputError(locate(path, line_no,
                              std::to_string(cells.size()) + " cells, the header has " +
                                  std::to_string(header.size())));
    }
    std::vector<double> row;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string& v = cells[c];
      if (c >= first && (v.empty() || v == "nan" || v == "NaN")) {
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
                                "column " + std::to_string(c + 1) + " ('" + header[c] +
                                    "'): not a number: '" + v + "'"));
      }
      row.push_back(d);
    }
    const double t = row[0];
    if (!take.t_s.empty() && t <= take.t_s.back()) {
      throw InputError(locate(path, line_no, "column 1 ('t'): time does not increase"));
    }
    take.t_s.push_back(t);
    if (has_frame) {
      if (row[1] < 0 || row[1] != std::floor(row[1]) ||
          (!take.frames.empty() && row[1] <= take.frames.back())) {
        throw InputError(
            locate(path, line_no, "column 2 ('frame'): not an increasing frame number"));
      }
      take.frames.push_back(static_cast<std::uint32_t>(row[1]));
    } else {
      take.frames.push_back(static_cast<std::uint32_t>(take.frames.size() + 1));
    }
    rows.push_back(
        std::vector<double>(row.begin() + static_cast<std::ptrdiff_t>(first), row.end()));
  }
  if (rows.size() < 2) {
    throw InputError(locate(path, line_no, "fewer than two samples"));
  }
  take.xyz_mm.resize(static_cast<Eigen::Index>(rows.size()),
                     static_cast<Eigen::Index>(3 * take.names.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t c = 0; c < rows[i].size(); ++c) {
      take.xyz_mm(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)) = rows[i][c];
    }
  }
  std::vector<double> dt;
  for (std::size_t i = 1; i < take.t_s.size(); ++i) {
    dt.push_back(take.t_s[i] - take.t_s[i - 1]);
  }
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  take.frequency_hz = 1.0 / dt[dt.size() / 2];
  return take;
}

MarkerTake readMarkerTake(const std::string& path) {
  if (endsWith(path, ".csv")) {
    return readFingertipCsv(path);
  }
  const host::MocapRecording rec = host::readMocapTsv(path);
  MarkerTake take;
  take.source = path;
  take.frequency_hz = rec.frequency_hz;
  take.names = rec.markers;
  take.t_s = rec.t_s;
  for (const int f : rec.frames) {
    if (f < 0) {
      throw InputError(locate(path, 0, "negative Frame number " + std::to_string(f)));
    }
    take.frames.push_back(static_cast<std::uint32_t>(f));
  }
  take.xyz_mm = rec.xyz_m * 1e3;  // NaN stays NaN: a lost marker is sent as NaN
  if (take.frames.empty()) {
    throw InputError(locate(path, 0, "no frames"));
  }
  return take;
}

std::uint32_t markerIdOf(const std::string& token, const std::vector<std::string>& names,
                         const std::string& field) {
  const bool numeric = !token.empty() && std::all_of(token.begin(), token.end(),
                                                     [](char c) { return c >= '0' && c <= '9'; });
  if (numeric) {
    const unsigned long id = std::stoul(token);
    if (id == 0 || (!names.empty() && id > names.size()) || id > 0xFFFFFFFFUL) {
      throw InputError(field + ": marker id " + token + " out of range (1.." +
                       std::to_string(names.size()) + ")");
    }
    return static_cast<std::uint32_t>(id);
  }
  const auto it = std::find(names.begin(), names.end(), token);
  if (it == names.end()) {
    std::string known;
    for (const auto& n : names) {
      known += (known.empty() ? "" : ", ") + n;
    }
    throw InputError(
        field + ": no marker '" + token + "'" +
        (names.empty() ? " (give --labels TAKE.tsv to use names)" : " (markers: " + known + ")"));
  }
  return static_cast<std::uint32_t>(it - names.begin() + 1);
}

}  // namespace skillsynth::host::teleop
