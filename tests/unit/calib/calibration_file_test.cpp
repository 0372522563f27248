// Pair CSV and calibration YAML: bad rows named by line, M round trips.
#include "skillsynth/host/calib/calibration_file.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "skillsynth/host/input_error.hpp"

namespace skillsynth::host::calib {
namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string readError(const std::string& path) {
  try {
    (void)readPointPairs(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CalibrationFile, ReadsPairsInAnyColumnOrder) {
  const std::string path = writeTemp("pairs_ok.csv",
                                     "# fingertips, mm\n"
                                     "gx,gy,gz,hx,hy,hz,finger\n"
                                     "1,2,3,4,5,6,0\n"
                                     "\n"
                                     "7,8,9,10,11,12,1\n");
  const PointPairs pairs = readPointPairs(path);
  ASSERT_EQ(pairs.h_mm.rows(), 2);
  EXPECT_EQ(pairs.h_mm.row(1), Eigen::RowVector3d(10, 11, 12));
  EXPECT_EQ(pairs.g_mm.row(0), Eigen::RowVector3d(1, 2, 3));
  EXPECT_EQ(pairs.lines, (std::vector<std::size_t>{3, 5}));
}

TEST(CalibrationFile, BadRowsAreNamedByLine) {
  EXPECT_NE(readError(writeTemp("p1.csv", "hx,hy,hz,gx,gy,gz\n1,2,3,4,5,6\n1,2,x,4,5,6\n"))
                .find("p1.csv:3: column 'hz': 'x' is not a finite number"),
            std::string::npos);
  EXPECT_NE(readError(writeTemp("p2.csv", "hx,hy,hz,gx,gy,gz\n1,2,3,4,5\n"))
                .find("p2.csv:2: expected 6 fields, got 5"),
            std::string::npos);
  EXPECT_NE(readError(writeTemp("p3.csv", "# c\nhx,hy,gx,gy,gz\n1,2,4,5,6\n"))
                .find("p3.csv:2: missing column 'hz'"),
            std::string::npos);
  EXPECT_NE(readError(writeTemp("p4.csv", "hx,hy,hz,gx,gy,gz\n1,2,nan,4,5,6\n")).find("p4.csv:2:"),
            std::string::npos);
  EXPECT_NE(readError("no_such_pairs.csv").find("cannot open"), std::string::npos);
}

TEST(CalibrationFile, YamlRoundTripsM) {
  FitResult fit;
  fit.m << 0.9, 0.1, 0.0, 0.0, -0.1, 0.95, 0.02, 0.0, 0.0, 0.01, 1.1, 0.0, 12.5, -3.25, 7.0, 1.0;
  fit.residuals_mm = {0.1, 0.2};
  const std::string path = writeTemp("calib.yaml", formatCalibrationYaml(fit, "pairs.csv"));
  EXPECT_EQ(readCalibrationYaml(path), fit.m);
  const std::string bad = writeTemp(
      "calib_bad.yaml", "m:\n  - [1, 0, 0, 0]\n  - [0, 1, 0]\n  - [0,0,1,0]\n  - [0,0,0,1]\n");
  try {
    (void)readCalibrationYaml(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("calib_bad.yaml:3"), std::string::npos) << e.what();
  }
}

// Found by tests/fuzz calibration_yaml: a document that is not a mapping
// escaped as YAML::BadSubscript ("operator[] call on a scalar") instead of
// an InputError naming the file, so `calibrate --apply` did not exit 2.
TEST(CalibrationFile, YamlThatIsNotAMappingIsInputError) {
  for (const std::string text : {"just a scalar\n", "- [1, 0, 0, 0]\n", "", "~\n"}) {
    try {
      (void)parseCalibrationYaml(text, "calib.yaml");
      FAIL() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("calib.yaml", 0), 0U) << e.what();
      EXPECT_NE(std::string(e.what()).find("'m'"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace skillsynth::host::calib
