#include "skillsynth/host/calib/numeric_csv.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "skillsynth/host/input_error.hpp"

namespace skillsynth::host::calib {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) {
    return "";
  }
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string item;
  while (std::getline(stream, item, ',')) {
    fields.push_back(trim(item));
  }
  if (!line.empty() && line.back() == ',') {
    fields.emplace_back();
  }
  return fields;
}

}  // namespace

int NumericCsv::find(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

int NumericCsv::require(const std::string& name) const {
  const int index = find(name);
  if (index < 0) {
    throw InputError(locate(source, header_line, "missing column '" + name + "'"));
  }
  return index;
}

NumericCsv parseNumericCsv(std::istream& in, const std::string& name) {
  NumericCsv csv;
  csv.source = name;
  std::vector<std::vector<double>> rows;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string text = trim(line);
    if (text.empty() || text[0] == '#') {
      continue;
    }
    const std::vector<std::string> fields = split(text);
    if (csv.columns.empty()) {
      for (const auto& f : fields) {
        if (f.empty()) {
          throw InputError(locate(name, number, "empty column name in the header"));
        }
        for (const auto& seen : csv.columns) {
          if (seen == f) {
            throw InputError(locate(name, number, "duplicate column '" + f + "'"));
          }
        }
        csv.columns.push_back(f);
      }
      csv.header_line = number;
      continue;
    }
    if (fields.size() != csv.columns.size()) {
      throw InputError(locate(name, number,
                              "expected " + std::to_string(csv.columns.size()) + " fields, got " +
                                  std::to_string(fields.size())));
    }
    std::vector<double> row;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      std::size_t used = 0;
      double value = NAN;
      try {
        value = std::stod(fields[i], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (fields[i].empty() || used != fields[i].size() || !std::isfinite(value)) {
        throw InputError(
            locate(name, number,
                   "column '" + csv.columns[i] + "': '" + fields[i] + "' is not a finite number"));
      }
      row.push_back(value);
    }
    rows.push_back(std::move(row));
    csv.lines.push_back(number);
  }
  if (csv.columns.empty()) {
    throw InputError(locate(name, 0, "no header row"));
  }
  csv.values.resize(static_cast<Eigen::Index>(rows.size()),
                    static_cast<Eigen::Index>(csv.columns.size()));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < csv.columns.size(); ++c) {
      csv.values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c];
    }
  }
  return csv;
}

NumericCsv readNumericCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw InputError(locate(path, 0, "cannot open the file"));
  }
  return parseNumericCsv(in, path);
}

}  // namespace skillsynth::host::calib
