// The Qualisys TSV reader (issue 14): markers by name whatever their order,
// missing samples made explicit, bad files refused with their line; the
// demonstration (down-sampling, speed) and the body frame.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/learn/demonstration.hpp"
#include "skillsynth/host/learn/manual_segmentation.hpp"
#include "skillsynth/host/learn/marker_frame.hpp"
#include "skillsynth/host/mocap_tsv.hpp"
#include "test_dirs.hpp"

namespace skillsynth::host::learn {
namespace {

namespace fs = std::filesystem;

std::string sourceFile(const std::string& relative) {
  return std::string(skillsynth::test::sourceDir()) + "/" + relative;
}

class TsvFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("skillsynth_tsv_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& text) const {
    std::string p = (dir_ / "run.tsv").string();
    std::ofstream(p) << text;
    return p;
  }
  /// Header lines of a two-marker file (line 5 is the Frame row).
  static std::string header() {
    return "NO_OF_FRAMES\t4\nFREQUENCY\t60\nDATA_INCLUDED\t3D\n"
           "MARKER_NAMES\tHand top\tBack top\n"
           "Frame\tTime\tHand top X\tHand top Y\tHand top Z\tBack top X\tBack top Y\tBack top Z\n";
  }
  fs::path dir_;
};

std::string expectInputError(const std::string& path) {
  try {
    (void)readMocapTsv(path);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << path;
  return "";
}

TEST(MocapReader, FindsMarkersByNameInAFileWithAnotherOrder) {
  // subject1_run1 lists Shoulder, Elbow, Hand top, ...; subject1_run3 starts
  // with the three back markers, so Hand top is the sixth marker there.
  const auto run1 = readMocapTsv(sourceFile("tests/data/pick_and_place_mocap/subject1_run1.tsv"));
  const auto run3 =
      readMocapTsv(sourceFile("tests/data/pick_and_place_mocap/subject1_run3_first30.tsv"));
  EXPECT_EQ(run1.marker("Hand top"), 2);
  EXPECT_EQ(run3.marker("Hand top"), 5);
  EXPECT_EQ(run3.marker("Back top"), 0);
  ASSERT_EQ(run3.frames.size(), 30U);
  EXPECT_EQ(run3.frames.front(), 531);
  EXPECT_EQ(run3.lines.front(), 12U);
  const Eigen::MatrixXd hand = markerTrack(run3, "Hand top");
  // Frame 531 of subject1_run3.tsv: Hand top 336.147 -357.795 183.614 mm.
  EXPECT_NEAR(hand(0, 0), 0.336147, 1e-12);
  EXPECT_NEAR(hand(0, 1), -0.357795, 1e-12);
  EXPECT_NEAR(hand(0, 2), 0.183614, 1e-12);
  EXPECT_FALSE(run3.missing.any());
}

TEST_F(TsvFile, MissingSamplesAreMarkedAndFilledOnlyWhenAsked) {
  // Frame 2: Hand top `null` (QTM), frame 3: Hand top 0 0 0 (older QTM).
  const std::string path = write(header() +
                                 "1\t0.000\t10\t20\t30\t1\t2\t3\n"
                                 "2\t0.017\tnull\tnull\tnull\t1\t2\t3\n"
                                 "3\t0.033\t0.000\t0.000\t0.000\t1\t2\t3\n"
                                 "4\t0.050\t40\t50\t60\t1\t2\t3\n");
  const auto rec = readMocapTsv(path);
  EXPECT_FALSE(rec.missing(0, 0));
  EXPECT_TRUE(rec.missing(1, 0));
  EXPECT_TRUE(rec.missing(2, 0));
  EXPECT_FALSE(rec.missing(1, 1));
  EXPECT_TRUE(std::isnan(rec.xyz_m(1, 0)));
  // Refused by default, naming the line of the first missing sample (line 7).
  try {
    (void)markerTrack(rec, "Hand top");
    ADD_FAILURE() << "gap not refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("run.tsv:7:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Hand top"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)markerTrack(rec, "Hand top", 1), InputError);  // gap of 2
  const Eigen::MatrixXd filled = markerTrack(rec, "Hand top", 2);
  EXPECT_NEAR(filled(1, 0), 0.020, 1e-12);  // 10 -> 40 mm in thirds
  EXPECT_NEAR(filled(2, 2), 0.050, 1e-12);
  EXPECT_NEAR(filled(3, 1), 0.050, 1e-12);
}

TEST_F(TsvFile, AGapAtTheStartCannotBeInterpolated) {
  const std::string path = write(header() +
                                 "1\t0.000\t\t\t\t1\t2\t3\n"
                                 "2\t0.017\t10\t20\t30\t1\t2\t3\n");
  const auto rec = readMocapTsv(path);
  try {
    (void)markerTrack(rec, "Hand top", 10);
    ADD_FAILURE() << "leading gap not refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("run.tsv:6:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("at the start"), std::string::npos) << e.what();
  }
}

TEST_F(TsvFile, BadFilesAreRefusedNamingTheLine) {
  EXPECT_NE(expectInputError(write(header() + "1\t0.0\t1\t2\t3\t1\t2\n")).find("run.tsv:6:"),
            std::string::npos);
  EXPECT_NE(
      expectInputError(write(header() + "1\t0.0\t1\t2\t3\t1\t2\t3\n2\t0.1\t1\tx\t3\t1\t2\t3\n"))
          .find("run.tsv:7: 'x' is not a number"),
      std::string::npos);
  EXPECT_NE(expectInputError(write(header() + "1\t0.0\t1\tnull\t3\t1\t2\t3\n"))
                .find("run.tsv:6: marker 'Hand top' has only some of X, Y, Z"),
            std::string::npos);
  EXPECT_NE(
      expectInputError(write(header() + "2\t0.0\t1\t2\t3\t1\t2\t3\n1\t0.1\t1\t2\t3\t1\t2\t3\n"))
          .find("run.tsv:7: Frame 1 does not follow frame 2"),
      std::string::npos);
  EXPECT_NE(expectInputError(write("FREQUENCY\t60\nFrame\tTime\n")).find("run.tsv:2:"),
            std::string::npos);
  EXPECT_NE(expectInputError((dir_ / "absent.tsv").string()).find("cannot open"),
            std::string::npos);
  EXPECT_NE(expectInputError(write(header() + "1\t0.0\t1\t2\t3\t1\t2\t3\t4\n"))
                .find("run.tsv:6: expected 8 fields, got 9"),
            std::string::npos);
  EXPECT_NE(expectInputError(write("MARKER_NAMES\tA\tB\nFrame\tTime\tA X\tA Y\tA Z\n"))
                .find("run.tsv:2: expected Frame, Time and X Y Z per marker"),
            std::string::npos);
  EXPECT_NE(expectInputError(write("FREQUENCY\t60\nMARKER_NAMES\tA\n1\t0.0\t1\t2\t3\n"))
                .find("run.tsv: no 'Frame Time ...' header row"),
            std::string::npos);
  EXPECT_NE(expectInputError(write(header())).find("run.tsv: no samples"), std::string::npos);
  EXPECT_NE(
      expectInputError(write("FREQUENCY\tsixty\n")).find("run.tsv:1: 'sixty' is not a number"),
      std::string::npos);
}

TEST_F(TsvFile, AnOlderExportsZeroPositionIsALostMarker) {
  const auto rec = readMocapTsv(write(header() + "1\t0.000\t0\t0\t0\t1\t2\t3\n"
                                                 "2\t0.017\t10\t0\t30\tnull\tnull\tnull\n"));
  EXPECT_TRUE(rec.missing(0, 0));
  EXPECT_TRUE(std::isnan(rec.xyz_m(0, 1)));
  EXPECT_FALSE(rec.missing(1, 0));  // one coordinate 0 is a position
  EXPECT_NEAR(rec.xyz_m(1, 2), 0.030, 1e-12);
  EXPECT_TRUE(rec.missing(1, 1));
  EXPECT_FALSE(rec.missing(0, 1));
  EXPECT_EQ(rec.lines, (std::vector<std::size_t>{6, 7}));
}

TEST(Demonstration, EveryThirdFrameAndItsSpeed) {
  const auto rec = readMocapTsv(sourceFile("tests/data/pick_and_place_mocap/subject1_run1.tsv"));
  const Demonstration d = makeDemonstration(rec);
  // 738 frames 690..1427 -> 246 samples at 20 Hz, frames 690, 693, ...
  ASSERT_EQ(d.size(), 246);
  EXPECT_EQ(d.frames[1], 693);
  EXPECT_EQ(d.frames.back(), 1425);
  EXPECT_NEAR(d.periodS(), 0.05, 1e-4);
  EXPECT_DOUBLE_EQ(d.speed_m_s(0), 0.0);
  const Eigen::MatrixXd hand = markerTrack(rec, "Hand top");
  EXPECT_EQ(d.position_m.row(2), hand.row(6));
  EXPECT_NEAR(d.speed_m_s(2), (hand.row(6) - hand.row(3)).norm() / (rec.t_s[6] - rec.t_s[3]),
              1e-12);
  // Hand speeds of a person placing objects: below 3 m/s, above 0.5 m/s at the peak.
  EXPECT_LT(d.speed_m_s.maxCoeff(), 3.0);
  EXPECT_GT(d.speed_m_s.maxCoeff(), 0.5);
}

TEST(BodyFrame, PointsOnTheBackAxesComeOutOnTheAxes) {
  // Back markers: left (0,0,0), right (0.2,0,0), top (0.1,0,0.3): x along
  // world x, z = x cross (top - mid) = world -y, y = z cross x = world z.
  const Eigen::MatrixXd top = Eigen::RowVector3d(0.1, 0.0, 0.3);
  const Eigen::MatrixXd left = Eigen::RowVector3d(0.0, 0.0, 0.0);
  const Eigen::MatrixXd right = Eigen::RowVector3d(0.2, 0.0, 0.0);
  const Eigen::Vector3d origin(0.1, 0.0, 0.1);  // centroid
  Eigen::MatrixXd points(3, 3);
  points.row(0) = (origin + Eigen::Vector3d(0.5, 0, 0)).transpose();
  points.row(1) = (origin + Eigen::Vector3d(0, 0, 0.5)).transpose();
  points.row(2) = (origin + Eigen::Vector3d(0, -0.5, 0)).transpose();
  const Eigen::MatrixXd body =
      inBodyFrame(points, top.replicate(3, 1), left.replicate(3, 1), right.replicate(3, 1));
  EXPECT_LT((body.row(0) - Eigen::RowVector3d(0.5, 0, 0)).norm(), 1e-12);
  EXPECT_LT((body.row(1) - Eigen::RowVector3d(0, 0.5, 0)).norm(), 1e-12);
  EXPECT_LT((body.row(2) - Eigen::RowVector3d(0, 0, 0.5)).norm(), 1e-12);
}

TEST(ManualSegmentation, ReadsTheShippedFileAndItsBorders) {
  const auto segs = readManualSegmentation(
      sourceFile("tests/data/pick_and_place_mocap/subject1_run1_manually_segmented.json"));
  ASSERT_EQ(segs.size(), 10U);
  EXPECT_EQ(segs[0].first_frame, 690);
  EXPECT_EQ(segs[0].last_frame, 734);
  EXPECT_TRUE(segs[0].isPart());
  EXPECT_EQ(segs[2].label, "approach_forward");
  EXPECT_FALSE(segs[2].isPart());
  const std::vector<int> borders = manualChangeFrames(segs);
  const std::vector<int> expected = {690,  734,  797,  820,  912,  971, 972,
                                     1027, 1094, 1185, 1289, 1323, 1427};
  EXPECT_EQ(borders, expected);
}

}  // namespace
}  // namespace skillsynth::host::learn
