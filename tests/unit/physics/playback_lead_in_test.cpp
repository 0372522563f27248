// The playback lead-in (session 13): the phase's shape, the values refused,
// the blend of neighbouring samples, and the bench's stream with and without
// one (the default must play every tape as before).

#include "skillsynth/host/physics/playback_lead_in.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/physics/bench_run.hpp"
#include "skillsynth/host/physics/improved_preparation.hpp"
#include "skillsynth/host/physics/swap_detector.hpp"
#include "skillsynth/host/physics/swap_suite.hpp"
#include "skillsynth/host/recording.hpp"
#include "test_dirs.hpp"

namespace {

namespace physics = skillsynth::host::physics;

TEST(PlaybackLeadIn, PhaseStartsSlowJoinsTheTapeClockAndLagsByHalfTheRateDeficit) {
  const physics::PlaybackLeadIn l{2.0, 0.5};
  ASSERT_TRUE(l.active());
  EXPECT_DOUBLE_EQ(physics::leadInPhaseS(l, 0.0), 0.0);
  // r0 t + (1 - r0) t^2 / (2 L): 0.5 + 0.5 / 4 at 1 s.
  EXPECT_DOUBLE_EQ(physics::leadInPhaseS(l, 1.0), 0.625);
  // At L: 0.5 * 2 + 0.5 * 4 / 4 = 1.5 = L - L (1 - r0) / 2.
  EXPECT_DOUBLE_EQ(physics::leadInPhaseS(l, 2.0), 1.5);
  EXPECT_DOUBLE_EQ(physics::leadInLagS(l), 0.5);
  EXPECT_DOUBLE_EQ(physics::leadInPhaseS(l, 10.0), 9.5);
  // Continuous at L, from either side.
  EXPECT_NEAR(physics::leadInPhaseS(l, 2.0 - 1e-9), 1.5, 2e-9);
  // The rate: r0 at the start, 1 at L and after (slopes by differences).
  const double h = 1e-6;
  EXPECT_NEAR(physics::leadInPhaseS(l, h) / h, 0.5, 1e-6);
  EXPECT_NEAR((physics::leadInPhaseS(l, 2.0) - physics::leadInPhaseS(l, 2.0 - h)) / h, 1.0, 1e-6);
  EXPECT_NEAR((physics::leadInPhaseS(l, 2.0 + h) - physics::leadInPhaseS(l, 2.0)) / h, 1.0, 1e-6);
  // Before the tape starts the clock is the tape's.
  EXPECT_DOUBLE_EQ(physics::leadInPhaseS(l, -0.75), -0.75);
}

TEST(PlaybackLeadIn, PhaseIsMonotoneForEveryScreenedSetting) {
  for (const double seconds : {1.0, 2.0, 3.0, 5.0}) {
    for (const double from : {0.3, 0.5, 0.7}) {
      const physics::PlaybackLeadIn l{seconds, from};
      double before = physics::leadInPhaseS(l, 0.0);
      for (int i = 1; i <= 8000; ++i) {
        const double t = 0.001 * i;
        const double now = physics::leadInPhaseS(l, t);
        ASSERT_GT(now, before) << seconds << " s from " << from << " at " << t;
        // Never ahead of the tape clock, never behind the slow start.
        ASSERT_LE(now, t);
        ASSERT_GE(now, from * t - 1e-12);
        before = now;
      }
    }
  }
}

TEST(PlaybackLeadIn, RateOneOrZeroSecondsIsTheIdentity) {
  for (const physics::PlaybackLeadIn l :
       {physics::PlaybackLeadIn{}, physics::PlaybackLeadIn{3.0, 1.0},
        physics::PlaybackLeadIn{0.0, 0.5}}) {
    EXPECT_FALSE(l.active());
    EXPECT_EQ(physics::leadInLagS(l), 0.0);
    for (const double t : {-1.0, 0.0, 0.01, 1.234567, 2.5, 59.9}) {
      EXPECT_EQ(physics::leadInPhaseS(l, t), t);
    }
  }
}

TEST(PlaybackLeadIn, BadValuesAreRefusedByName) {
  const auto message = [](const physics::PlaybackLeadIn& l) {
    try {
      physics::checkLeadIn(l);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({3.0, 0.5}), "no error");
  EXPECT_EQ(message({0.0, 1.0}), "no error");
  EXPECT_EQ(message({600.0, 1e-3}), "no error");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const double s : {-0.1, 600.5, nan, std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(message({s, 0.5}).rfind("lead-in seconds: ", 0), 0U) << message({s, 0.5});
  }
  for (const double r : {0.0, -0.5, 1.01, nan}) {
    EXPECT_EQ(message({3.0, r}).rfind("lead-in from rate: ", 0), 0U) << message({3.0, r});
  }
}

TEST(PlaybackLeadIn, BlendIsTheNeighbouringSamplesWrappedAroundTheLoop) {
  const double dt = 1.0 / 30.0;
  physics::TapeBlend b = physics::tapeBlendAt(0.0, dt, 28);
  EXPECT_EQ(b.first, 0U);
  EXPECT_EQ(b.second, 1U);
  EXPECT_EQ(b.weight, 0.0);
  b = physics::tapeBlendAt(2.25 * dt, dt, 28);
  EXPECT_EQ(b.first, 2U);
  EXPECT_EQ(b.second, 3U);
  EXPECT_NEAR(b.weight, 0.25, 1e-9);
  // The loop's last sample blends into its first: the prepared loop's seam.
  b = physics::tapeBlendAt(27.5 * dt, dt, 28);
  EXPECT_EQ(b.first, 27U);
  EXPECT_EQ(b.second, 0U);
  EXPECT_NEAR(b.weight, 0.5, 1e-9);
  b = physics::tapeBlendAt((28.0 * 3 + 5.75) * dt, dt, 28);
  EXPECT_EQ(b.first, 5U);
  EXPECT_NEAR(b.weight, 0.75, 1e-6);
}

// The lead-in in the swap-improve line: written after "kicks off" at full
// precision, read back to the bit; old lines mean none; a bad field named.
TEST(PlaybackLeadIn, TheSwapImproveLineCarriesIt) {
  skillsynth::host::traj::PrepareOptions p;
  p.speedup = 8.0867158942232589;
  p.sigma2_s2 = 0.16853870973393617;
  p.kernels_per_s = 8.1751641799123522;
  p.loop_blend_s = 0.097654752270895845;
  p.kicks = false;
  const physics::PlaybackLeadIn l{3.0, 0.1 + 0.2};  // 0.30000000000000004
  const std::string comment = physics::improvedPreparationComment(p, l);
  EXPECT_NE(comment.find(" s, kicks off, lead-in 3 s from 0.30000000000000004"), std::string::npos)
      << comment;
  // Inactive: the line as before.
  EXPECT_EQ(physics::improvedPreparationComment(p, physics::PlaybackLeadIn{3.0, 1.0}),
            physics::improvedPreparationComment(p));
  skillsynth::host::Recording tape;
  for (const std::string& line : {comment, comment + ", kicks (rad @ period share) 0.07@0.11"}) {
    tape.comments = {line};
    const auto got = physics::improvedPlayback(tape, "soft.csv");
    ASSERT_TRUE(got.has_value()) << line;
    EXPECT_FALSE(got->prepare.kicks);
    EXPECT_EQ(got->prepare.speedup, p.speedup);
    EXPECT_EQ(got->lead_in.seconds, 3.0);
    EXPECT_EQ(got->lead_in.from_rate, 0.1 + 0.2);
    EXPECT_EQ(physics::improvedPreparation(tape, "soft.csv")->loop_blend_s, p.loop_blend_s);
  }
  // With kicks on the field follows the loop blend directly.
  p.kicks = true;
  tape.comments = {physics::improvedPreparationComment(p, physics::PlaybackLeadIn{1.0, 0.5})};
  EXPECT_TRUE(physics::improvedPlayback(tape, "on.csv")->prepare.kicks);
  EXPECT_EQ(physics::improvedPlayback(tape, "on.csv")->lead_in.from_rate, 0.5);
  // The shipped tape's line (session 12) has none.
  const std::string shipped =
      std::string(skillsynth::test::sourceDir()) + "/config/tapes/swap_placed_sub1s.csv";
  const auto old = physics::improvedPlayback(skillsynth::host::readRecording(shipped), shipped);
  ASSERT_TRUE(old.has_value());
  EXPECT_FALSE(old->lead_in.active());

  const auto message = [&](const std::string& line) {
    tape.comments = {line};
    try {
      (void)physics::improvedPlayback(tape, "bad.csv");
    } catch (const skillsynth::host::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string head = "swap-improve: alpha 6, sigma2 0.2 s^2, 8 kernels/s, loop blend 0.2 s";
  EXPECT_NE(message(head + ", kicks off, lead-in 3 from 0.5")
                .find("bad.csv: '# swap-improve:' line: lead-in: 'lead-in L s from R' expected, "
                      "not 'lead-in 3 from 0.5'"),
            std::string::npos)
      << message(head + ", kicks off, lead-in 3 from 0.5");
  EXPECT_NE(message(head + ", lead-in 3 s from 0").find("line: lead-in: lead-in from rate: "),
            std::string::npos)
      << message(head + ", lead-in 3 s from 0");
  EXPECT_NE(message(head + ", lead-in -2 s from 0.5").find("line: lead-in: lead-in seconds: "),
            std::string::npos);
  // The lead-in after the kicks' list or twice is no field the reader knows.
  EXPECT_NE(message(head + ", lead-in 3 s from 0.5, kicks off").find("kicks: after the loop blend"),
            std::string::npos);
}

struct ShippedTape {
  physics::BenchModel model;
  physics::ActuatorTape tape;
};

// swap_placed_sub1s.csv as judged (without kicks, a 28-sample loop).
ShippedTape shippedTape() {
  ShippedTape s;
  s.model = physics::loadBenchModel(std::string(skillsynth::test::sourceDir()) +
                                    "/config/gifu_hand.yaml");
  const std::string path =
      std::string(skillsynth::test::sourceDir()) + "/config/tapes/swap_placed_sub1s.csv";
  const skillsynth::host::Recording rec = skillsynth::host::readRecording(path);
  const auto p = physics::improvedPreparation(rec, path);
  if (p) {
    s.tape =
        physics::prepareForBench(rec, path, physics::TapeCondition{"improved", *p}, s.model.robot);
  }
  return s;
}

void expectSameTrace(const physics::RunResult& a, const physics::RunResult& b) {
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t i = 0; i < a.trace.size(); ++i) {
    ASSERT_EQ(a.trace[i].t_s, b.trace[i].t_s) << i;
    ASSERT_EQ(a.trace[i].a, b.trace[i].a) << "sample " << i;
    ASSERT_EQ(a.trace[i].b, b.trace[i].b) << "sample " << i;
  }
  EXPECT_EQ(a.tracking_rms_rad, b.tracking_rms_rad);
  EXPECT_EQ(a.tracking_max_rad, b.tracking_max_rad);
}

// Without a lead-in (the default, 0 s or from rate 1) every run is the one
// before the lead-in existed: the same trajectory to the bit, and the shipped
// tape's pinned nominal first seconds (session 12: the first swap at 1.26 s,
// one per 0.934 s).
TEST(PlaybackLeadIn, TheDefaultStreamIsTheTapeAsBefore) {
  const ShippedTape s = shippedTape();
  ASSERT_EQ(s.tape.samples.size(), 28U);
  const physics::RunConditions nominal =
      physics::seededConditions(physics::nominalSuite().front(), 1);
  physics::RunOptions run;
  run.seconds = 4.0;
  const physics::RunResult plain = physics::runBench(s.model, s.tape, nominal, run);
  for (const physics::PlaybackLeadIn l :
       {physics::PlaybackLeadIn{3.0, 1.0}, physics::PlaybackLeadIn{0.0, 0.3}}) {
    physics::RunOptions same = run;
    same.lead_in = l;
    expectSameTrace(plain, physics::runBench(s.model, s.tape, nominal, same));
  }
  const physics::SwapCount c = physics::countSwaps(plain.trace, 0.0);
  EXPECT_FALSE(c.dropped);
  ASSERT_GE(c.events.size(), 3U);
  EXPECT_NEAR(c.events.front().t_s, 1.26, 0.02);
}

// With one, the first cycles are slower: from rate 0.5 over 3 s the tape's
// phase reaches its first loop (0.933 s) at 1.6 s, not 0.933 s, so the first
// swap comes later, and after the ramp the loop swaps at its own period.
TEST(PlaybackLeadIn, ALeadInSlowsTheFirstSwapsAndThenPlaysTheLoop) {
  const ShippedTape s = shippedTape();
  const physics::RunConditions nominal =
      physics::seededConditions(physics::nominalSuite().front(), 1);
  physics::RunOptions run;
  run.seconds = 8.0;
  const physics::RunResult plain = physics::runBench(s.model, s.tape, nominal, run);
  run.lead_in = physics::PlaybackLeadIn{3.0, 0.5};
  const physics::RunResult soft = physics::runBench(s.model, s.tape, nominal, run);
  const physics::SwapCount p = physics::countSwaps(plain.trace, 0.0);
  const physics::SwapCount c = physics::countSwaps(soft.trace, 0.0);
  EXPECT_EQ(soft.fault, "none");
  EXPECT_FALSE(c.dropped);
  ASSERT_GE(c.events.size(), 5U);
  ASSERT_GE(p.events.size(), 5U);
  EXPECT_GT(c.events.front().t_s, p.events.front().t_s + 0.3);
  // Lag 0.75 s once the ramp is over: the same swaps, that much later.
  const double last_soft = c.events.back().t_s;
  const double prev_soft = c.events[c.events.size() - 2].t_s;
  EXPECT_GT(last_soft, 3.5);
  EXPECT_NEAR(last_soft - prev_soft, 28.0 / 30.0, 0.1);
}

}  // namespace
