// The CSV of fingertip positions (teleop/marker_take.hpp): what it reads,
// and bad input refused naming file, line and column.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/teleop/marker_take.hpp"

namespace skillsynth::host::teleop {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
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
