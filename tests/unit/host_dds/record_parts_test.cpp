// `skillsynth record`'s parts that need no controller: the time each state
// sample is recorded at, and the recording made of the samples.

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "record_clock.hpp"
#include "record_output.hpp"

namespace {

using skillsynth::cli::RecordClock;

TEST(RecordClock, CyclesTimesThePeriodAndRepeatsSkipped) {
  RecordClock clock(0.002);  // 500 Hz
  EXPECT_EQ(clock.timeOf(1000, 7'000'000'123), 0.0);
  // The stamp's jitter does not reach the time: 3 cycles later is 6 ms.
  EXPECT_EQ(clock.timeOf(1003, 7'000'006'999), 3 * 0.002);
  EXPECT_EQ(clock.timeOf(1003, 7'000'007'000), std::nullopt);  // the same cycle again
  EXPECT_EQ(clock.timeOf(1001, 7'000'002'000), std::nullopt);  // late
  EXPECT_EQ(clock.timeOf(1010, 0), 10 * 0.002);
}

TEST(RecordClock, WithoutAPeriodTheStampsGiveTheTime) {
  RecordClock clock(0.0);
  EXPECT_EQ(clock.timeOf(5, 2'000'000'000), 0.0);
  EXPECT_DOUBLE_EQ(clock.timeOf(6, 2'001'500'000).value(), 0.0015);
  EXPECT_EQ(clock.timeOf(6, 2'003'000'000), std::nullopt);
}

TEST(RecordOutput, TheCommentSaysTheSignalAndTheTiming) {
  EXPECT_EQ(skillsynth::cli::recordComment("gifu_hand", "setpoint", 0.0),
            "recorded by skillsynth record from robot gifu_hand (setpoint: the desired angles "
            "the stream asked for), every state sample at its cycle time");
  EXPECT_EQ(skillsynth::cli::recordComment("gifu_hand", "reference", 30.0),
            "recorded by skillsynth record from robot gifu_hand (reference in force, after the "
            "RT side's limiter), resampled onto t = k / 30.000000 s");
  EXPECT_EQ(skillsynth::cli::recordComment("ur5", "measured", 0.0),
            "recorded by skillsynth record from robot ur5 (measured positions), every state "
            "sample at its cycle time");
}

TEST(RecordOutput, TheRecordingHasARadColumnPerJoint) {
  const skillsynth::host::Recording rec = skillsynth::cli::recordingOf(
      {"thumb_cmc", "index_prox"}, {0.0, 0.5}, {{0.1, 0.2}, {0.3, 0.4}}, "from a test");
  EXPECT_EQ(rec.comments, std::vector<std::string>{"from a test"});
  EXPECT_EQ(rec.columns, (std::vector<std::string>{"thumb_cmc_rad", "index_prox_rad"}));
  EXPECT_EQ(rec.t_s, (std::vector<double>{0.0, 0.5}));
  ASSERT_EQ(rec.values.rows(), 2);
  ASSERT_EQ(rec.values.cols(), 2);
  EXPECT_EQ(rec.values(1, 0), 0.3);
  EXPECT_EQ(rec.values(0, 1), 0.2);
}

}  // namespace
