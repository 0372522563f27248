// prepare on the recordings users have (issue 9): long takes, 500 Hz logs,
// kicks kept in time, no counter-jumps, options with bounds.

#include <gtest/gtest.h>

#include <cmath>

#include "skillsynth/host/traj/prepare.hpp"
#include "tape_fixtures.hpp"

namespace skillsynth::host::traj {
namespace {

using test::PlantedKick;
using test::smoothMotion;
using test::Tape;
using test::twoSineTape;

constexpr double kDeg = kRadPerDeg;

// The smooth part of the output: the fit at the warped times.
Eigen::MatrixXd smoothOf(const PreparedTrajectory& p, double alpha) {
  return p.fit->evaluate(alpha * p.t_s);
}

// Item 1: the smoothing error does not grow with T. Before: 18.9 deg at t = 0
// for T = 15 s, 47.7 deg for 30 s, RMS 16.6 deg for 60 s.
class LongTake : public ::testing::TestWithParam<double> {};

TEST_P(LongTake, SmoothingErrorStaysSmallAtEveryDuration) {
  const Tape tape = twoSineTape(GetParam(), 30.0, 4);
  PrepareOptions o;
  o.kicks = false;
  const PreparedTrajectory p = prepareTrajectory(tape.t_s, tape.values_rad, o);
  ASSERT_EQ(p.values_rad.rows(), tape.values_rad.rows());
  const double err = (p.values_rad - tape.values_rad).cwiseAbs().maxCoeff();
  EXPECT_LT(err, 0.1 * kDeg) << "T = " << GetParam();
  EXPECT_NEAR(static_cast<double>(p.fit->basis.size()), kStudyKernelsPerS * GetParam(), 1.0);
  EXPECT_TRUE(p.warnings.empty()) << p.warnings.front();
  // The kernels cover both ends alike.
  EXPECT_NEAR(p.fit->basis.centers_s[0],
              p.duration_s - p.fit->basis.centers_s[p.fit->basis.size() - 1], 1e-9);
  // The smoothing makes no step the tape did not have.
  EXPECT_LT(p.max_change_after_rad.maxCoeff(), p.max_change_before_rad.maxCoeff() + 0.05 * kDeg);
}

INSTANTIATE_TEST_SUITE_P(Durations, LongTake, ::testing::Values(7.5, 15.0, 30.0, 60.0));

TEST(LongTake, FiveHundredHertzThirtySeconds) {
  const Tape tape = twoSineTape(30.0, 500.0, 2);
  PrepareOptions o;
  o.kicks = false;
  o.output_rate_hz = 30.0;
  const PreparedTrajectory p = prepareTrajectory(tape.t_s, tape.values_rad, o);
  const Tape ref = twoSineTape(30.0, 30.0, 2);
  ASSERT_EQ(p.values_rad.rows(), ref.values_rad.rows());
  Eigen::Index row = 0;
  Eigen::Index col = 0;
  const double err = (p.values_rad - ref.values_rad).cwiseAbs().maxCoeff(&row, &col);
  EXPECT_LT(err, 0.2 * kDeg) << "at t = " << p.t_s[row] << " joint " << col << " of T "
                             << p.duration_s << " N " << p.fit->basis.size();
  EXPECT_TRUE(p.warnings.empty());
}

TEST(LongTake, SparseKernelsAreWarnedAbout) {
  const Tape tape = twoSineTape(15.0, 30.0, 1);
  PrepareOptions o;
  o.kernels = 30;  // 0.5 s apart, sigma 0.32 s
  const PreparedTrajectory p = prepareTrajectory(tape.t_s, tape.values_rad, o);
  ASSERT_FALSE(p.warnings.empty());
  EXPECT_NE(p.warnings.front().find("kernel spacing 0.5 s is wider than sigma"), std::string::npos)
      << p.warnings.front();
}

TEST(LongTake, AFitFarFromTheTapeIsWarnedAbout) {
  const Tape tape = twoSineTape(15.0, 30.0, 1);
  PrepareOptions o;
  o.kernels = 8;
  const PreparedTrajectory p = prepareTrajectory(tape.t_s, tape.values_rad, o);
  bool residual = false;
  for (const std::string& w : p.warnings) {
    residual = residual || w.find("the fit misses the tape by up to") != std::string::npos;
  }
  EXPECT_TRUE(residual);
}

TEST(LongTake, FromToCutsOneSwapOutOfATake) {
  const Tape tape = twoSineTape(60.0, 30.0, 2);
  PrepareOptions o;
  o.kicks = false;
  o.from_s = 10.0;
  o.to_s = 17.5;
  const PreparedTrajectory p = prepareTrajectory(tape.t_s, tape.values_rad, o);
  EXPECT_EQ(p.first_sample, 300);
  EXPECT_NEAR(p.duration_s, 7.5, 1e-9);
  EXPECT_EQ(p.fit->basis.size(), 60);
  ASSERT_EQ(p.values_rad.rows(), 226);
  EXPECT_LT((p.values_rad - tape.values_rad.middleRows(300, 226)).cwiseAbs().maxCoeff(),
            0.1 * kDeg);
  o.from_s = 70.0;
  o.to_s = 80.0;
  EXPECT_THROW((void)prepareTrajectory(tape.t_s, tape.values_rad, o), PrepareError);
}

// Item 2: kicks are found per tape cycle, whatever the sample rate. Before:
// no kick at all in the swap resampled to 500 Hz.
TEST(TapeRate, KicksOfA500HzTapeAreTheSwapsKicks) {
  const Tape slow = test::swapTape();
  const Tape fast = test::swapTape(500.0);
  const PreparedTrajectory ps = prepareTrajectory(slow.t_s, slow.values_rad, PrepareOptions{});
  PrepareOptions o;
  o.output_rate_hz = 30.0;
  const PreparedTrajectory pf = prepareTrajectory(fast.t_s, fast.values_rad, o);
  ASSERT_EQ(ps.kicks.size(), 3U);
  ASSERT_EQ(pf.kicks.size(), 3U);
  for (std::size_t k = 0; k < 3; ++k) {
    const Kick& a = ps.kicks[k].kick;
    const Kick& b = pf.kicks[k].kick;
    EXPECT_EQ(a.joint, b.joint);
    // The 500 Hz grid does not hold 1/30 s multiples: within a sample.
    EXPECT_NEAR(fast.t_s[b.start_sample], slow.t_s[a.start_sample], 1.0 / 500.0) << k;
    EXPECT_NEAR(b.duration_s, 1.0 / 30.0, 1.0 / 500.0) << k;
    EXPECT_NEAR(b.amplitudeRad(), a.amplitudeRad(), 0.05 * kDeg) << k;
  }
  // The idle crop is in time too: both keep the same swap.
  EXPECT_NEAR(pf.duration_s, ps.duration_s, 2.0 / 30.0);
  EXPECT_LT((pf.values_rad.topRows(std::min(pf.values_rad.rows(), ps.values_rad.rows())) -
             ps.values_rad.topRows(std::min(pf.values_rad.rows(), ps.values_rad.rows())))
                .cwiseAbs()
                .maxCoeff(),
            0.3 * kDeg);
}

struct RateSpeed {
  double rate_hz;
  double alpha;
};

class KickInTime : public ::testing::TestWithParam<RateSpeed> {};

// Item 2: each kick's increment rises by its amplitude over its recorded
// duration, starting at the output sample nearest t_start / alpha, at every
// output rate and speed-up. Before: the three samples were written at the
// output spacing (6 ms at 500 Hz instead of 33 ms).
TEST_P(KickInTime, AmplitudeAndDurationKeptAtEveryRateAndSpeed) {
  const auto [rate, alpha] = GetParam();
  const Tape tape = test::swapTape();
  PrepareOptions o;
  o.output_rate_hz = rate;
  o.speedup = alpha;
  const PreparedTrajectory p = prepareTrajectory(tape.t_s, tape.values_rad, o);
  ASSERT_EQ(p.kicks.size(), 3U);
  const Eigen::MatrixXd inc = p.values_rad - smoothOf(p, alpha);
  for (const PlacedKick& pk : p.kicks) {
    const Eigen::Index j = pk.kick.joint;
    EXPECT_NEAR(pk.start_s, tape.t_s[pk.kick.start_sample] / alpha, 0.5 / rate + 1e-12);
    EXPECT_NEAR(pk.kick.amplitudeRad(), 8.0 * kDeg * (pk.kick.changeRad() > 0 ? 1 : -1),
                1.0 * kDeg);  // the planted 8 deg, give or take the tremor
    for (Eigen::Index m = 0; m < p.values_rad.rows(); ++m) {
      const double s = p.t_s[m] - pk.start_s;
      const double want = s <= 0.0 ? 0.0
                          : s >= pk.kick.duration_s
                              ? pk.kick.amplitudeRad()
                              : pk.kick.amplitudeRad() * s / pk.kick.duration_s;
      ASSERT_NEAR(inc(m, j), want, 1e-9) << "joint " << j << " sample " << m;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Rates, KickInTime,
                         ::testing::Values(RateSpeed{30, 1}, RateSpeed{30, 2.5}, RateSpeed{100, 1},
                                           RateSpeed{100, 2.5}, RateSpeed{500, 1},
                                           RateSpeed{500, 2.5}, RateSpeed{500, 1.7}));

// Item 3: the fit never sees the kick, so the output does not move against it
// before it comes. Before: -1 deg in the samples before an 8 deg kick.
class NoCounterJump : public ::testing::TestWithParam<double> {};

TEST_P(NoCounterJump, OutputFollowsTheTapeAroundAKick) {
  const double alpha = GetParam();
  const PlantedKick kick{1, 4.0};
  const Tape tape = twoSineTape(7.5, 30.0, 2, {kick});
  PrepareOptions o;
  o.speedup = alpha;
  const PreparedTrajectory p = prepareTrajectory(tape.t_s, tape.values_rad, o);
  ASSERT_EQ(p.kicks.size(), 1U);
  const PlacedKick& pk = p.kicks[0];
  // The tape at the output's warped time, the rise kept at its own duration.
  double worst = 0.0;
  for (Eigen::Index m = 0; m < p.values_rad.rows(); ++m) {
    const double t = alpha * p.t_s[m];
    const double after = p.t_s[m] - pk.start_s;
    const double rise = std::clamp(after / kick.rise_s, 0.0, 1.0);
    const double decay = std::exp(-std::max(0.0, t - kick.t_s - kick.rise_s) / kick.decay_s);
    const double want =
        smoothMotion(1, t) + kick.amplitude_rad * rise * (t > kick.t_s ? decay : 1.0);
    worst = std::max(worst, std::abs(p.values_rad(m, 1) - want));
  }
  EXPECT_LT(worst, 0.3 * kDeg) << "alpha " << alpha;
  EXPECT_NEAR(pk.kick.amplitudeRad(), kick.amplitude_rad, 0.05 * kDeg);
  // The other joint has no kick and is the smooth motion.
  for (Eigen::Index m = 0; m < p.values_rad.rows(); ++m) {
    ASSERT_NEAR(p.values_rad(m, 0), smoothMotion(0, alpha * p.t_s[m]), 0.05 * kDeg) << m;
  }
}

INSTANTIATE_TEST_SUITE_P(Speedups, NoCounterJump, ::testing::Values(1.0, 2.5));

// Item 3 inside the loop blend window: a kick there rides on the blend, so
// the only step above the threshold is the kick's, and the wrap is smooth.
TEST(NoCounterJump, KickInsideTheLoopBlendWindowRidesOnTheBlend) {
  const PlantedKick kick{0, 7.3, 8.0 * kDeg, 1.0 / 30.0, 0.05};
  const Tape tape = twoSineTape(7.5, 30.0, 1, {kick});
  PrepareOptions o;
  o.loop = true;
  o.idle_threshold_rad = 0.0;
  const PreparedTrajectory p = prepareTrajectory(tape.t_s, tape.values_rad, o);
  ASSERT_EQ(p.kicks.size(), 1U);
  const Eigen::Index n = p.values_rad.rows();
  ASSERT_GT(p.kicks[0].output_sample, p.loop_window_start);
  ASSERT_LT(p.kicks[0].output_sample, n);
  for (Eigen::Index m = 1; m <= n; ++m) {
    const double step = p.values_rad(m % n, 0) - p.values_rad(m - 1, 0);
    if (m == p.kicks[0].output_sample) {
      EXPECT_NEAR(step, kick.amplitude_rad, 1.5 * kDeg);
    } else {
      EXPECT_LT(std::abs(step), 2.0 * kDeg) << "step into sample " << m % n;
    }
  }
}

// Item 6: options out of their bounds are refused before any work.
TEST(PrepareBounds, OptionsOutOfBoundsAreRefused) {
  const Tape tape = twoSineTape(2.0, 30.0, 1);
  const auto refused = [&](const PrepareOptions& o) {
    try {
      (void)prepareTrajectory(tape.t_s, tape.values_rad, o);
    } catch (const PrepareError&) {
      return true;
    }
    return false;
  };
  PrepareOptions o;
  o.speedup = 1e-9;
  EXPECT_TRUE(refused(o));
  o = {};
  o.output_rate_hz = 1e9;
  EXPECT_TRUE(refused(o));
  o = {};
  o.kernels = 100000;
  EXPECT_TRUE(refused(o));
  o = {};
  o.kernels_per_s = 1e6;
  EXPECT_TRUE(refused(o));
  o = {};
  o.cycle_rate_hz = 0.0;
  EXPECT_TRUE(refused(o));
  EXPECT_FALSE(refused(PrepareOptions{}));
}

TEST(PrepareBounds, AFitTooLargeIsRefusedWithItsNumbers) {
  const Tape tape = twoSineTape(60.0, 2000.0, 1);
  PrepareOptions o;
  o.kernels_per_s = 900.0;  // 54000 kernels
  try {
    (void)prepareTrajectory(tape.t_s, tape.values_rad, o);
    FAIL();
  } catch (const PrepareError& e) {
    EXPECT_NE(std::string(e.what()).find("54000 kernels"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace skillsynth::host::traj
