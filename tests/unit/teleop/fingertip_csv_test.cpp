// The CSV of fingertip positions (teleop/marker_take.hpp): what it reads,
// and bad input refused naming file, line and column.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/teleop/marker_take.hpp"

namespace skillsynth::host::teleop {
namespace {

std::string write(const std::string& name, const std::string& text) {
  std::string path = (std::filesystem::temp_directory_path() / name).string();
  base::writeFileAtomically(path, text);
  return path;
}

std::string errorOf(const std::string& text) {
  try {
    (void)readMarkerTake(write("fingertip_csv_test_bad.csv", text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(FingertipCsv, ReadsFramesTimesAndLostMarkers) {
  const std::string path = write("fingertip_csv_test.csv",
                                 "# from a glove\n"
                                 "t,frame,Index_x_mm,Index_y_mm,Index_z_mm,Thumb_x_mm,Thumb_y_mm,"
                                 "Thumb_z_mm\n"
                                 "0.00,10,1,2,3,4,5,6\n"
                                 "0.01,11,1.5,2,3,,,\n"
                                 "0.02,13,2,2,3,nan,5,6\n");
  const MarkerTake take = readMarkerTake(path);
  EXPECT_EQ(take.names, (std::vector<std::string>{"Index", "Thumb"}));
  EXPECT_EQ(take.frames, (std::vector<std::uint32_t>{10, 11, 13}));
  EXPECT_NEAR(take.frequency_hz, 100.0, 1e-9);
  const MarkerPacket p = take.packetOf(1);
  ASSERT_EQ(p.markers.size(), 2U);
  EXPECT_EQ(p.frame, 11U);
  EXPECT_EQ(p.markers[0].id, 1U);
  EXPECT_FLOAT_EQ(p.markers[0].x_mm, 1.5F);
  EXPECT_TRUE(std::isnan(p.markers[1].x_mm));  // lost: sent as NaN
  EXPECT_TRUE(std::isnan(take.packetOf(2).markers[1].x_mm));
  EXPECT_FLOAT_EQ(take.packetOf(2).markers[1].y_mm, 5.0F);
}

TEST(FingertipCsv, WithoutAFrameColumnFramesCountFromOneAndTheRateIsTheMedianInterval) {
  // One late sample (0.02 -> 0.05) moves the mean interval, not the median.
  const MarkerTake take = readMarkerTake(write("fingertip_csv_test_frameless.csv",
                                               "t,Tip_x_mm,Tip_y_mm,Tip_z_mm\n"
                                               "0.00,1,2,3\n"
                                               "0.01,1,2,3\n"
                                               "\n"
                                               "# paused\n"
                                               "0.02,1,2,3\n"
                                               "0.05,7,8,9\n"));
  EXPECT_EQ(take.names, (std::vector<std::string>{"Tip"}));
  EXPECT_EQ(take.frames, (std::vector<std::uint32_t>{1, 2, 3, 4}));
  EXPECT_EQ(take.t_s, (std::vector<double>{0.0, 0.01, 0.02, 0.05}));
  EXPECT_NEAR(take.frequency_hz, 100.0, 1e-9);
  ASSERT_EQ(take.xyz_mm.rows(), 4);
  ASSERT_EQ(take.xyz_mm.cols(), 3);
  EXPECT_EQ(take.xyz_mm(3, 2), 9.0);
}

TEST(FingertipCsv, BadFramesSamplesAndNamesAreRefused) {
  EXPECT_NE(errorOf("t,frame,Index_x_mm,Index_y_mm,Index_z_mm\n0,5,1,2,3\n0.1,5,1,2,3\n")
                .find(":3: column 2 ('frame'): not an increasing frame number"),
            std::string::npos);
  EXPECT_NE(errorOf("t,frame,Index_x_mm,Index_y_mm,Index_z_mm\n0,5.5,1,2,3\n0.1,6,1,2,3\n")
                .find(":2: column 2 ('frame'): not an increasing frame number"),
            std::string::npos);
  EXPECT_NE(errorOf("# one\nt,Index_x_mm,Index_y_mm,Index_z_mm\n0,1,2,3\n\n")
                .find(":4: fewer than two samples"),
            std::string::npos);
  EXPECT_NE(errorOf("t,_x_mm,_y_mm,_z_mm\n").find(":1: column 2 ('_x_mm'): expected NAME_x_mm"),
            std::string::npos);
  EXPECT_NE(errorOf("t,frame\n").find(":1: header: 0 position columns"), std::string::npos);
  EXPECT_NE(errorOf("# only a comment\n").find(":1: header: expected t"), std::string::npos);
  try {
    (void)readFingertipCsv("/nonexistent/fingertips.csv");
    FAIL() << "a missing file was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fingertips.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
}

TEST(FingertipCsv, BadInputNamesLineAndColumn) {
  EXPECT_NE(errorOf("time,Index_x_mm,Index_y_mm,Index_z_mm\n").find(":1: header: expected t"),
            std::string::npos);
  EXPECT_NE(errorOf("t,Index_x_mm,Index_y_mm,Index_Z_mm\n0,1,2,3\n0.1,1,2,3\n")
                .find(":1: column 4 ('Index_Z_mm'): expected Index_z_mm"),
            std::string::npos);
  EXPECT_NE(errorOf("t,Index_x_mm,Index_y_mm\n").find("expected three (x, y, z) per marker"),
            std::string::npos);
  EXPECT_NE(errorOf("t,Index_x_mm,Index_y_mm,Index_z_mm\n0,1,2,3\n0.1,1,abc,3\n")
                .find(":3: column 3 ('Index_y_mm'): not a number: 'abc'"),
            std::string::npos);
  EXPECT_NE(errorOf("t,Index_x_mm,Index_y_mm,Index_z_mm\n0,1,2,3\n0,1,2,3\n")
                .find(":3: column 1 ('t'): time does not increase"),
            std::string::npos);
  EXPECT_NE(errorOf("t,Index_x_mm,Index_y_mm,Index_z_mm\n0,1,2,3\n0.1,1,2\n")
                .find(":3: 3 cells, the header has 4"),
            std::string::npos);
}

}  // namespace
}  // namespace skillsynth::host::teleop
