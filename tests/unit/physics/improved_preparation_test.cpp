// The preparation swap-improve writes into its tape, read back by swap-bench
// --improved: to the last bit, refused when malformed or when the tape was
// prepared already.

#include "skillsynth/host/physics/improved_preparation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/physics/keyframe_tape.hpp"
#include "skillsynth/host/physics/swap_improve.hpp"
#include "skillsynth/host/physics/swap_suite.hpp"
#include "skillsynth/host/traj/prepare_recording.hpp"
#include "test_dirs.hpp"

namespace {

namespace host = skillsynth::host;
namespace physics = skillsynth::host::physics;

const std::string kRobot = std::string(skillsynth::test::sourceDir()) + "/config/gifu_hand.yaml";

// Through the CSV text, as a user's file goes.
host::Recording throughCsv(const host::Recording& rec) {
  std::istringstream in(host::formatRecording(rec));
  return host::parseRecording(in, "tape.csv");
}

TEST(ImprovedPreparation, RoundTripsToTheLastBit) {
  const physics::BenchModel model = physics::loadBenchModel(kRobot);
  Eigen::VectorXd x = physics::improveStart(physics::initialKeyframes(), 6.0);
  // Values with no short decimal form.
  x[physics::ImproveLayout::kAlpha] = std::log2(2.0 * std::numbers::pi);
  x[physics::ImproveLayout::kSigma2] = 1.0 / 3.0;
  x[physics::ImproveLayout::kKernels] = std::sqrt(61.0);
  x[physics::ImproveLayout::kLoopBlend] = std::nextafter(0.2257, 1.0);
  const host::traj::PrepareOptions want = physics::improvedPrepareOptions(x);
  const host::Recording tape =
      throughCsv(physics::improvedKeyframeTape(physics::initialKeyframes(), x, 7.5, model.robot));
  const auto got = physics::improvedPreparation(tape, "tape.csv");
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->speedup, want.speedup);
  EXPECT_EQ(got->sigma2_s2, want.sigma2_s2);
  EXPECT_EQ(got->kernels_per_s, want.kernels_per_s);
  EXPECT_EQ(got->loop_blend_s, want.loop_blend_s);
  EXPECT_TRUE(got->loop && got->kicks && got->smooth);
  EXPECT_NEAR(got->speedup, 2.0 * std::numbers::pi, 1e-12);

  // What swap-bench plays from it is what swap-improve judged.
  physics::TapeCondition bench = physics::preparedCondition(got->speedup);
  bench.prepare.sigma2_s2 = got->sigma2_s2;
  bench.prepare.kernels_per_s = got->kernels_per_s;
  bench.prepare.loop_blend_s = got->loop_blend_s;
  const physics::ActuatorTape played =
      physics::prepareForBench(tape, "tape.csv", bench, model.robot);
  const physics::ActuatorTape judged =
      physics::improvedTape(model, physics::initialKeyframes(), x, 7.5);
  ASSERT_EQ(played.samples.size(), judged.samples.size());
  ASSERT_FALSE(played.samples.empty());
  for (std::size_t i = 0; i < played.samples.size(); ++i) {
    ASSERT_EQ(played.samples[i], judged.samples[i]) << "sample " << i;
  }
}

TEST(ImprovedPreparation, ReadsTheShippedFastTape) {
  const host::Recording tape = host::readRecording(std::string(skillsynth::test::sourceDir()) +
                                                   "/config/tapes/swap_faster.csv");
  const auto got = physics::improvedPreparation(tape, "swap_faster.csv");
  ASSERT_TRUE(got.has_value());
  EXPECT_DOUBLE_EQ(got->speedup, 6.284);
  EXPECT_DOUBLE_EQ(got->sigma2_s2, 0.2397);
  EXPECT_DOUBLE_EQ(got->kernels_per_s, 7.986);
  EXPECT_DOUBLE_EQ(got->loop_blend_s, 0.2257);
  EXPECT_TRUE(got->kicks);  // a line from before "kicks off": prepared with them
}

// Session 12's field: "kicks off" after the loop blend (swap-improve
// --no-kicks), before the kicks' list or alone; anything else there names the
// field.
TEST(ImprovedPreparation, KicksOffIsReadAndABadKicksFieldNamed) {
  host::traj::PrepareOptions off;
  off.speedup = 7.8;
  off.sigma2_s2 = 0.1;
  off.kernels_per_s = 8.0;
  off.loop_blend_s = 0.1;
  off.kicks = false;
  const std::string comment = physics::improvedPreparationComment(off);
  EXPECT_EQ(comment,
            "swap-improve: alpha 7.7999999999999998, sigma2 0.10000000000000001 s^2, 8 kernels/s, "
            "loop blend 0.10000000000000001 s, kicks off");
  host::Recording tape;
  for (const std::string& line :
       {comment, comment + ", kicks (rad @ period share) 0.0693809@0.112397"}) {
    tape.comments = {line};
    const auto got = physics::improvedPreparation(tape, "off.csv");
    ASSERT_TRUE(got.has_value()) << line;
    EXPECT_FALSE(got->kicks) << line;
    EXPECT_EQ(got->speedup, 7.8);
    EXPECT_EQ(got->loop_blend_s, 0.1);
  }
  off.kicks = true;
  tape.comments = {physics::improvedPreparationComment(off)};
  EXPECT_TRUE(physics::improvedPreparation(tape, "on.csv")->kicks);

  tape.comments = {
      "swap-improve: alpha 6, sigma2 0.2 s^2, 8 kernels/s, loop blend 0.2 s, kicks no"};
  try {
    (void)physics::improvedPreparation(tape, "bad.csv");
    ADD_FAILURE() << "no error";
  } catch (const host::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv: '# swap-improve:' line: kicks: after the loop "
                                         "blend 'kicks off', 'lead-in L s from R' or the kicks' "
                                         "list"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("not ', kicks no'"), std::string::npos) << e.what();
  }
}

TEST(ImprovedPreparation, AbsentMalformedOrPreparedAlready) {
  host::Recording tape;
  tape.comments = {"swap-search params: 1,2,3"};
  EXPECT_FALSE(physics::improvedPreparation(tape, "plain.csv").has_value());

  const auto message = [](const host::Recording& r) {
    try {
      (void)physics::improvedPreparation(r, "bad.csv");
    } catch (const host::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  tape.comments = {"swap-improve: alpha 6.2, sigma2 0.2 s^2, loop blend 0.2 s"};
  EXPECT_NE(message(tape).find("bad.csv: '# swap-improve:' line is not"), std::string::npos)
      << message(tape);
  tape.comments = {"swap-improve: alpha -1, sigma2 0.2 s^2, 8 kernels/s, loop blend 0.2 s"};
  EXPECT_NE(message(tape).find("out of range"), std::string::npos) << message(tape);
  tape.comments = {"swap-improve: alpha nan, sigma2 0.2 s^2, 8 kernels/s, loop blend 0.2 s"};
  EXPECT_NE(message(tape).find("out of range"), std::string::npos) << message(tape);

  // swap-improve's -o output carries the line and its own preparation.
  tape.comments = {"swap-improve: alpha 6, sigma2 0.2 s^2, 8 kernels/s, loop blend 0.2 s",
                   std::string(host::traj::kPreparedComment) + " from x.csv: T = 1 s"};
  EXPECT_NE(message(tape).find("prepared already"), std::string::npos) << message(tape);
}

}  // namespace
