#include "skillsynth/host/recording.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "skillsynth/host/input_error.hpp"

namespace skillsynth::host {
namespace {

Recording parse(const std::string& text) {
  std::istringstream in(text);
  return parseRecording(in, "rec.csv");
}

// Expects InputError whose message is exactly "rec.csv:<line>: ..." and contains `what`.
void expectRefused(const std::string& text, std::size_t line, const std::string& what) {
  try {
    (void)parse(text);
    FAIL() << "accepted:\n" << text;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    const std::string prefix = line == 0 ? "rec.csv: " : "rec.csv:" + std::to_string(line) + ": ";
    EXPECT_EQ(msg.rfind(prefix, 0), 0U) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

TEST(Recording, ParsesCommentsHeaderAndRows) {
  const auto rec = parse(
      "# synthetic\n"
      "#no space\n"
      "t,thumb_j1_deg,index_prox_rad\n"
      "0,1.5,0.25\n"
      "\n"
      "# a comment between rows\n"
      "0.5, -2 ,+1e-3\r\n");
  ASSERT_EQ(rec.comments.size(), 3U);
  EXPECT_EQ(rec.comments[0], "synthetic");
  EXPECT_EQ(rec.comments[1], "no space");
  EXPECT_EQ(rec.columns, (std::vector<std::string>{"thumb_j1_deg", "index_prox_rad"}));
  ASSERT_EQ(rec.sampleCount(), 2U);
  EXPECT_EQ(rec.jointCount(), 2U);
  EXPECT_EQ(rec.t_s[1], 0.5);
  EXPECT_EQ(rec.values(0, 0), 1.5);
  EXPECT_EQ(rec.values(1, 0), -2.0);
  EXPECT_EQ(rec.values(1, 1), 1e-3);
  EXPECT_EQ(rec.sample_lines, (std::vector<std::size_t>{4, 7}));
}

TEST(Recording, ConvertsUnitsPerColumn) {
  auto rec = parse("t,a_deg,b_rad\n0,180,1\n1,-90,2\n");
  const Eigen::MatrixXd rad = valuesRad(rec);
  EXPECT_DOUBLE_EQ(rad(0, 0), std::numbers::pi);
  EXPECT_DOUBLE_EQ(rad(1, 0), -std::numbers::pi / 2);
  EXPECT_EQ(rad(1, 1), 2.0);
  Eigen::MatrixXd back = rad;
  back(0, 0) = std::numbers::pi / 4;
  setValuesFromRad(rec, back);
  EXPECT_DOUBLE_EQ(rec.values(0, 0), 45.0);
  EXPECT_EQ(rec.values(1, 1), 2.0);
  EXPECT_THROW(setValuesFromRad(rec, Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
}

TEST(Recording, NameHelpers) {
  EXPECT_TRUE(hasAngleSuffix("index_prox_deg"));
  EXPECT_TRUE(hasAngleSuffix("x_rad"));
  EXPECT_FALSE(hasAngleSuffix("_deg"));
  EXPECT_FALSE(hasAngleSuffix("index_prox"));
  EXPECT_FALSE(hasAngleSuffix("index_prox_mm"));
  EXPECT_EQ(columnUnit("a_deg"), AngleUnit::kDeg);
  EXPECT_EQ(columnUnit("a_rad"), AngleUnit::kRad);
  EXPECT_THROW((void)columnUnit("a_m"), std::invalid_argument);
  EXPECT_EQ(jointName("index_prox_deg"), "index_prox");
  EXPECT_EQ(columnName("thumb_j1", AngleUnit::kRad), "thumb_j1_rad");
  EXPECT_DOUBLE_EQ(toRad(90.0, AngleUnit::kDeg), std::numbers::pi / 2);
  EXPECT_EQ(toRad(0.3, AngleUnit::kRad), 0.3);
  EXPECT_DOUBLE_EQ(fromRad(std::numbers::pi, AngleUnit::kDeg), 180.0);
}

TEST(Recording, RefusesMalformedInputWithFileAndLine) {
  expectRefused("", 0, "empty");
  expectRefused("# only a comment\n", 0, "empty");
  expectRefused("t,a_deg\n", 0, "no samples");
  expectRefused("time,a_deg\n0,1\n", 1, "first column must be 't'");
  expectRefused("t\n0\n", 1, "no joint column");
  expectRefused("# c\nt,a_deg,b_mm\n0,1,2\n", 2, "'b_mm' must be a joint name ending in _deg");
  expectRefused("t,a_deg,a_deg\n", 1, "joint 'a' appears twice");
  expectRefused("t,a_deg,a_rad\n", 1, "joint 'a' appears twice");
  // Found by tests/fuzz recording_csv: a carriage return inside a name was
  // read, and the writer then refused the recording (std::invalid_argument
  // "bad column name" from `skillsynth prepare` instead of a file:line error).
  expectRefused("# c\nt,thumb_\rj1_deg\n0,1\n", 2, "column 2 has a control character");
  expectRefused("t,a_deg,b\tc_rad\n0,1,2\n", 1, "column 3 has a control character");
  expectRefused("t,a_deg,b_deg\n0,1,2\n1,2\n", 3, "expected 3 columns");
  expectRefused("t,a_deg,b_deg\n0,1,2\n1,2,3,4\n", 3, "found 4");
  expectRefused("t,a_deg\n0,1\n1,x\n", 3, "'x' is not a number");
  expectRefused("t,a_deg\n0,1\n1,2.5abc\n", 3, "not a number");
  expectRefused("t,a_deg\n0,1\n1,\n", 3, "not a number");
  expectRefused("t,a_deg\n0,nan\n", 2, "not finite");
  expectRefused("t,a_deg\n0,1\n1,-inf\n", 3, "not finite");
  expectRefused("t,a_deg\n0,1\n1,1e999\n", 3, "not finite");
  expectRefused("t,a_deg\n0,1\n0.5,1\n0.5,2\n", 4, "not after the previous");
  expectRefused("t,a_deg\n0,1\n0.5,1\n0.25,2\n", 4, "not after the previous");
}

TEST(Recording, ReadFileErrorsNameThePath) {
  const auto dir = std::filesystem::temp_directory_path() / "skillsynth_recording_test";
  std::filesystem::create_directories(dir);
  const auto path = (dir / "bad.csv").string();
  {
    std::ofstream out(path);
    out << "t,a_deg\n0,1\n0.1,oops\n";
  }
  try {
    (void)readRecording(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":3: column 'a_deg': 'oops' is not a number");
  }
  EXPECT_THROW((void)readRecording((dir / "missing.csv").string()), InputError);
  std::filesystem::remove_all(dir);
}

TEST(Recording, WriteReadRoundTripIsExact) {
  Recording rec;
  rec.comments = {"made by a test", "two\nlines"};
  rec.columns = {"thumb_j1_deg", "index_prox_rad"};
  rec.t_s = {0.0, 1.0 / 30.0, 2.0 / 30.0};
  rec.values.resize(3, 2);
  rec.values << 0.1, std::numbers::pi / 7, -12.345678901234567, 1e-300, 89.99999999999999, -0.0;
  const auto dir = std::filesystem::temp_directory_path() / "skillsynth_recording_rt";
  std::filesystem::create_directories(dir);
  const auto path = (dir / "out.csv").string();
  writeRecording(path, rec);
  const auto back = readRecording(path);
  EXPECT_EQ(back.comments, (std::vector<std::string>{"made by a test", "two", "lines"}));
  EXPECT_EQ(back.columns, rec.columns);
  EXPECT_EQ(back.t_s, rec.t_s);
  EXPECT_EQ(back.values, rec.values);
  // Only the target remains: the temporary file was renamed.
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1U);
  std::filesystem::remove_all(dir);
}

TEST(Recording, WriterRefusesInconsistentRecording) {
  Recording rec;
  rec.columns = {"a_deg"};
  rec.t_s = {0.0, 1.0};
  rec.values = Eigen::MatrixXd::Zero(3, 1);
  EXPECT_THROW((void)formatRecording(rec), std::invalid_argument);
  rec.values = Eigen::MatrixXd::Zero(2, 1);
  rec.columns = {"a_mm"};
  EXPECT_THROW((void)formatRecording(rec), std::invalid_argument);
  rec.columns = {"a_deg"};
  EXPECT_EQ(formatRecording(rec), "t,a_deg\n0,0\n1,0\n");
}

}  // namespace
}  // namespace skillsynth::host
