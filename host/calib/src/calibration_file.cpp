#include "skillsynth/host/calib/calibration_file.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <iomanip>
#include <iterator>
#include <sstream>

#include "skillsynth/host/calib/numeric_csv.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/yaml_line.hpp"

namespace skillsynth::host::calib {

namespace {

PointPairs pointPairsFrom(const NumericCsv& csv, const std::string& path, bool with_g) {
  PointPairs pairs;
  const Eigen::Index n = csv.values.rows();
  pairs.h_mm.resize(n, 3);
  pairs.g_mm.resize(with_g ? n : 0, 3);
  const char* const h_names[3] = {"hx", "hy", "hz"};
  const char* const g_names[3] = {"gx", "gy", "gz"};
  for (int k = 0; k < 3; ++k) {
    pairs.h_mm.col(k) = csv.values.col(csv.require(h_names[k]));
    if (with_g) {
      pairs.g_mm.col(k) = csv.values.col(csv.require(g_names[k]));
    }
  }
  pairs.lines = csv.lines;
  if (n == 0) {
    throw InputError(locate(path, 0, "no data rows"));
  }
  return pairs;
}

}  // namespace

PointPairs readPointPairs(const std::string& path, bool with_g) {
  return pointPairsFrom(readNumericCsv(path), path, with_g);
}

PointPairs parsePointPairs(std::istream& in, const std::string& name, bool with_g) {
  return pointPairsFrom(parseNumericCsv(in, name), name, with_g);
}

std::string formatCalibrationYaml(const FitResult& fit, const std::string& pairs_file) {
  std::ostringstream out;
  out << std::setprecision(17);
  out << "# skillsynth calibrate: [g 1] = [h 1] M (row vectors, mm), fitted from " << pairs_file
      << "\n";
  out << "model: " << modelName(fit.model) << "\n";
  out << "m:\n";
  for (int r = 0; r < 4; ++r) {
    out << "  - [" << fit.m(r, 0) << ", " << fit.m(r, 1) << ", " << fit.m(r, 2) << ", "
        << fit.m(r, 3) << "]\n";
  }
  out << std::setprecision(6);
  out << "scale: " << fit.scale << "\n";
  out << "points: " << fit.residuals_mm.size() << "\n";
  out << "rms_mm: " << fit.rms_mm << "\n";
  out << "max_mm: " << fit.max_mm << "\n";
  out << "condition_h: " << fit.condition_h << "\n";
  out << "residuals_mm: [";
  for (std::size_t i = 0; i < fit.residuals_mm.size(); ++i) {
    out << (i ? ", " : "") << fit.residuals_mm[i];
  }
  out << "]\n";
  return out.str();
}

Eigen::Matrix4d readCalibrationYaml(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(locate(path, 0, "cannot read the file"));
  }
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parseCalibrationYaml(text, path);
}

Eigen::Matrix4d parseCalibrationYaml(const std::string& text, const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(locate(path, yamlLine(e.mark), e.msg));
  }
  // Indexing a scalar or a sequence throws YAML::BadSubscript: check the shape first.
  if (!root.IsMap()) {
    throw InputError(
        locate(path, yamlLine(root), "expected a mapping with 'm' (4 rows of 4 numbers)"));
  }
  const YAML::Node m = root["m"];
  if (!m || !m.IsSequence() || m.size() != 4) {
    throw InputError(locate(path, yamlLine(m), "'m' must be 4 rows of 4 numbers"));
  }
  Eigen::Matrix4d out;
  for (std::size_t r = 0; r < 4; ++r) {
    if (!m[r].IsSequence() || m[r].size() != 4) {
      throw InputError(locate(path, yamlLine(m[r]), "'m' row must have 4 numbers"));
    }
    for (std::size_t c = 0; c < 4; ++c) {
      try {
        out(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = m[r][c].as<double>();
      } catch (const YAML::Exception&) {
        throw InputError(locate(path, yamlLine(m[r][c]), "'m' entry is not a number"));
      }
    }
  }
  if (!out.allFinite()) {
    throw InputError(locate(path, 0, "'m' has non-finite entries"));
  }
  return out;
}

}  // namespace skillsynth::host::calib
