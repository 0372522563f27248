// `skillsynth play`'s parts that need no controller: the recording's checks,
// where each publication falls in it, the interpolated setpoint, and the
// matching of the file's columns to the controller's joints.

#include "play_tape.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "play_column_plan.hpp"
#include "skillsynth/host/input_error.hpp"

namespace {

namespace fs = std::filesystem;
using skillsynth::cli::ColumnPlan;
using skillsynth::cli::planColumns;
using skillsynth::cli::PlayPublication;
using skillsynth::cli::PlayTape;

class PlayTapeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("skillsynth_play_tape_" +
            std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) const {
    std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }

  /// Three samples 0.1 s apart: a 0 -> 0.2 -> 0.4, b 1 -> 1 -> 0.
  PlayTape threeSamples() const {
    return PlayTape::load(write("three.csv", "t,a_rad,b_rad\n0,0,1\n0.1,0.2,1\n0.2,0.4,0\n"));
  }

  fs::path dir_;
};

/// The message of the InputError `f` throws ("" when it does not).
template <typename F>
std::string refusal(F f) {
  try {
    f();
  } catch (const skillsynth::host::InputError& e) {
    return e.what();
  }
  return "";
}

TEST_F(PlayTapeTest, TheFileIsRefusedWithItsLineBeforeAnythingIsSent) {
  std::string many = "t";
  std::string row = "0";
  for (int j = 0; j < 33; ++j) {
    many += ",j" + std::to_string(j) + "_rad";
    row += ",0";
  }
  const std::string wide = write("wide.csv", many + "\n" + row + "\n");
  EXPECT_EQ(refusal([&] { (void)PlayTape::load(wide); }), wide + ": 33 joints, at most 32");
  // 45 in a _rad column: degrees, most likely; the third line is the second sample.
  const std::string deg = write("deg.csv", "# a comment\nt,a_rad\n0,0.5\n0.1,45\n");
  EXPECT_EQ(refusal([&] { (void)PlayTape::load(deg); }),
            deg + ":4: column 'a_rad': more than one turn from 0; is the unit right?");
  // Degrees in a _deg column are fine, and the joint names drop the unit.
  const PlayTape ok = PlayTape::load(write("ok.csv", "t,a_deg,b_rad\n0,45,0.1\n0.1,350,0.2\n"));
  EXPECT_EQ(ok.joints(), (std::vector<std::string>{"a", "b"}));
  EXPECT_NEAR(ok.spanS(), 0.1, 1e-12);
}

TEST_F(PlayTapeTest, AtTheFilesRateEachRowOnceOrLoopedWithTheFilesSpacing) {
  const PlayTape tape = threeSamples();
  const auto p2 = tape.publication(2, 0.0, false);
  ASSERT_TRUE(p2.has_value());
  EXPECT_NEAR(p2->t_local_s, 0.2, 1e-12);
  EXPECT_NEAR(p2->t_rel_s, 0.2, 1e-12);
  EXPECT_EQ(p2->loop, 0U);
  EXPECT_FALSE(tape.publication(3, 0.0, false).has_value());
  // Looped: a pass lasts the span plus one mean interval (0.3 s), so row 0
  // of the second pass comes 0.1 s after the last row of the first.
  const auto p4 = tape.publication(4, 0.0, true);
  ASSERT_TRUE(p4.has_value());
  EXPECT_EQ(p4->loop, 1U);
  EXPECT_NEAR(p4->t_local_s, 0.1, 1e-12);
  EXPECT_NEAR(p4->t_rel_s, 0.4, 1e-12);
}

TEST_F(PlayTapeTest, AtAFixedRateUntilTheSpanOrAroundTheLoop) {
  const PlayTape tape = threeSamples();
  // 50 Hz over a 0.2 s span: k = 0..10, the last at the span itself.
  ASSERT_TRUE(tape.publication(10, 50.0, false).has_value());
  EXPECT_NEAR(tape.publication(10, 50.0, false)->t_local_s, 0.2, 1e-12);
  EXPECT_FALSE(tape.publication(11, 50.0, false).has_value());
  const auto p = tape.publication(17, 50.0, true);  // 0.34 s: 0.04 s into the second pass
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->loop, 1U);
  EXPECT_NEAR(p->t_rel_s, 0.34, 1e-12);
  EXPECT_NEAR(p->t_local_s, 0.04, 1e-12);
}

TEST_F(PlayTapeTest, TheSetpointIsInterpolatedInTheControllersOrderWithHeldJoints) {
  const PlayTape tape = threeSamples();
  ColumnPlan plan;
  plan.source = {1, -1, 0};  // controller: b, a held, a
  const std::vector<double> held = {9.0, 0.7, 9.0};
  double q[3] = {};
  tape.positionsAt(0.05, plan, held, q);
  EXPECT_NEAR(q[0], 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(q[1], 0.7);
  EXPECT_NEAR(q[2], 0.1, 1e-12);
  tape.positionsAt(0.175, plan, held, q);
  EXPECT_NEAR(q[0], 0.25, 1e-12);
  EXPECT_NEAR(q[2], 0.35, 1e-12);
  // Past the span (the wrap interval of a loop) the last row holds.
  tape.positionsAt(0.29, plan, held, q);
  EXPECT_NEAR(q[0], 0.0, 1e-12);
  EXPECT_NEAR(q[2], 0.4, 1e-12);
}

TEST(PlayColumnPlan, ColumnsFollowTheControllersJointsByName) {
  const std::vector<std::string> controller = {"thumb", "index", "middle"};
  const ColumnPlan plan =
      planColumns("f.csv", {"middle", "thumb", "index"}, controller, false, false);
  EXPECT_EQ(plan.source, (std::vector<int>{1, 2, 0}));
  EXPECT_TRUE(plan.held.empty());
  const ColumnPlan held = planColumns("f.csv", {"middle"}, controller, false, true);
  EXPECT_EQ(held.source, (std::vector<int>{-1, -1, 0}));
  EXPECT_EQ(held.held, (std::vector<std::string>{"thumb", "index"}));
}

TEST(PlayColumnPlan, AMismatchIsRefusedNamingTheColumnOrTheJoint) {
  const std::vector<std::string> controller = {"thumb", "index", "middle"};
  EXPECT_EQ(refusal([&] {
              (void)planColumns("f.csv", {"index", "wrist"}, controller, false, true);
            }),
            "f.csv: column 3 ('wrist') is not a joint of the controller (thumb, index, middle); "
            "--file-order sends the columns as they are");
  EXPECT_EQ(refusal([&] { (void)planColumns("f.csv", {"index"}, controller, false, false); }),
            "f.csv: no column for controller joint 'thumb' (and 1 more); --hold-missing holds "
            "the joints the file lacks where they are");
  EXPECT_EQ(refusal([&] {
              (void)planColumns("f.csv", {"a", "b"}, controller, true, false);
            }),
            "f.csv: 2 joint columns for --file-order, the controller has 3 actuators");
}

TEST(PlayColumnPlan, FileOrderTakesTheColumnsAsTheyAreWithOrWithoutAController) {
  const ColumnPlan known =
      planColumns("f.csv", {"x", "y", "z"}, std::vector<std::string>{"a", "b", "c"}, true, false);
  EXPECT_EQ(known.source, (std::vector<int>{0, 1, 2}));
  const ColumnPlan unknown = planColumns("f.csv", {"x", "y"}, std::nullopt, true, false);
  EXPECT_EQ(unknown.source, (std::vector<int>{0, 1}));
  EXPECT_TRUE(unknown.held.empty());
}

}  // namespace
