#include "skillsynth/host/traj/prepare.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "skillsynth/host/traj/synth_demo.hpp"

namespace skillsynth::host::traj {
namespace {

constexpr double kDeg = kRadPerDeg;

// The synthetic swap in rad: 226 moving samples, 30 idle, three kicks.
struct Demo {
  Eigen::VectorXd t_s;
  Eigen::MatrixXd values_rad;
  SyntheticSwap swap;
};

Demo demo(std::uint64_t seed = 1) {
  Demo d;
  d.swap = synthesizeBallSwap(seed);
  d.t_s = Eigen::Map<const Eigen::VectorXd>(d.swap.recording.t_s.data(),
                                            static_cast<Eigen::Index>(d.swap.recording.t_s.size()));
  d.values_rad = valuesRad(d.swap.recording);
  return d;
}

class PrepareSpeedup : public ::testing::TestWithParam<double> {};

// Step 5's promise: whatever the smoothing and the time warp did, the output
// changes over each kick's rise by the kick's amplitude on top of the smooth
// curve (at the tape's rate the rise is one output interval).
TEST_P(PrepareSpeedup, KeepsTheAmplitudeOfEveryKick) {
  const Demo d = demo();
  PrepareOptions o;
  o.speedup = GetParam();
  const PreparedTrajectory p = prepareTrajectory(d.t_s, d.values_rad, o);
  ASSERT_EQ(p.kicks.size(), 3U);
  const Eigen::MatrixXd smooth = p.fit->evaluate(o.speedup * p.t_s);
  for (const PlacedKick& k : p.kicks) {
    EXPECT_EQ(k.kick.start_sample + 1, k.kick.sample);
    EXPECT_NEAR(k.start_s, std::round(d.t_s[k.kick.start_sample] * 30.0 / o.speedup) / 30.0, 1e-12);
    const Eigen::Index m = k.output_sample;
    const Eigen::Index j = k.kick.joint;
    ASSERT_GE(m, 1);
    ASSERT_LT(m, p.values_rad.rows());
    EXPECT_NEAR(p.t_s[m], k.start_s + 1.0 / 30.0, 1e-9);
    const double step = p.values_rad(m, j) - p.values_rad(m - 1, j);
    EXPECT_NEAR(step - (smooth(m, j) - smooth(m - 1, j)), k.kick.amplitudeRad(), 1e-12);
    // The amplitude is the recorded change less the slope's share.
    const double original = d.values_rad(k.kick.sample, j) - d.values_rad(k.kick.sample - 1, j);
    EXPECT_EQ(k.kick.changeRad(), original);
    EXPECT_NEAR(k.kick.amplitudeRad(), original - k.kick.slope_rad_s / 30.0, 1e-12);
    EXPECT_GT(std::abs(k.kick.amplitudeRad()), 4.5 * kDeg);
  }
}

// Output duration is T / alpha within one output sample, never beyond it.
TEST_P(PrepareSpeedup, OutputDurationIsTOverAlpha) {
  const Demo d = demo();
  for (const double rate : {0.0, 30.0, 100.0, 500.0}) {
    PrepareOptions o;
    o.speedup = GetParam();
    o.output_rate_hz = rate;
    const PreparedTrajectory p = prepareTrajectory(d.t_s, d.values_rad, o);
    const double out_rate = rate > 0.0 ? rate : 30.0;
    EXPECT_NEAR(p.output_rate_hz, out_rate, 1e-9);
    const double target = p.duration_s / o.speedup;
    EXPECT_LE(p.outputDurationS(), target + 1e-9) << rate;
    EXPECT_GT(p.outputDurationS(), target - 1.0 / out_rate) << rate;
    EXPECT_NEAR(p.t_s[1] - p.t_s[0], 1.0 / out_rate, 1e-12);
  }
}

// The loop: the step from the last sample back to the first, and every other
// step, stays below the kick threshold, except at the kicks.
TEST_P(PrepareSpeedup, LoopClosureLeavesOnlyTheKicksAboveThreshold) {
  const Demo d = demo();
  PrepareOptions o;
  o.speedup = GetParam();
  o.loop = true;
  const PreparedTrajectory p = prepareTrajectory(d.t_s, d.values_rad, o);
  const Eigen::MatrixXd& v = p.values_rad;
  const Eigen::Index n = v.rows();
  EXPECT_EQ(p.loop_window_start, n - 1 - 9);  // 0.3 s at 30 Hz
  EXPECT_TRUE(p.warnings.empty());
  int above = 0;
  for (Eigen::Index m = 1; m <= n; ++m) {
    for (Eigen::Index j = 0; j < v.cols(); ++j) {
      const double change = v(m % n, j) - v(m - 1, j);
      if (std::abs(change) > o.kick_threshold_rad) {
        ++above;
        bool is_kick = false;
        for (const PlacedKick& k : p.kicks) {
          is_kick = is_kick || (k.kick.joint == j && k.output_sample == m);
        }
        EXPECT_TRUE(is_kick) << "step into sample " << m << " of joint " << j << ": "
                             << change / kDeg << " deg";
      }
    }
  }
  EXPECT_EQ(above, 3);
  // The end is not where the swap ended: the blend really moved it to the start.
  EXPECT_LT((v.row(n - 1) - v.row(0)).cwiseAbs().maxCoeff(), 4.5 * kDeg);
  EXPECT_LT(p.max_change_after_rad.maxCoeff(), 9.0 * kDeg);
}

INSTANTIATE_TEST_SUITE_P(Speedups, PrepareSpeedup, ::testing::Values(1.0, 1.7, 2.5));

TEST(Prepare, CropsTheIdleTailOfTheDemo) {
  const Demo d = demo();
  const PreparedTrajectory p = prepareTrajectory(d.t_s, d.values_rad, PrepareOptions{});
  // The idle part starts at sample 225; tremor keeps the swap moving up to there.
  EXPECT_LE(p.kept_samples, d.swap.idle_start_sample + 1);
  EXPECT_GE(p.kept_samples, d.swap.idle_start_sample - 3);
  EXPECT_NEAR(p.duration_s, static_cast<double>(p.kept_samples - 1) / 30.0, 1e-12);
  EXPECT_NEAR(p.input_rate_hz, 30.0, 1e-9);
}

TEST(Prepare, SmoothingAloneWashesTheKicksOut) {
  const Demo d = demo();
  PrepareOptions o;
  o.kicks = false;
  const PreparedTrajectory p = prepareTrajectory(d.t_s, d.values_rad, o);
  EXPECT_EQ(p.kicks.size(), 3U);  // still found and reported
  EXPECT_LT(p.max_change_after_rad.maxCoeff(), 4.5 * kDeg);
  EXPECT_GT(p.max_change_before_rad.maxCoeff(), 4.5 * kDeg);
  // The Gaussians follow the tape closely elsewhere: the RMS residual of a
  // joint without kick is well under a degree.
  EXPECT_LT(p.rms_residual_rad[0], 0.5 * kDeg);
  EXPECT_GT(p.rms_residual_rad[0], 0.0);
}

TEST(Prepare, RawTapeAtSpeedOneIsTheCroppedInput) {
  const Demo d = demo();
  PrepareOptions o;
  o.smooth = false;
  const PreparedTrajectory p = prepareTrajectory(d.t_s, d.values_rad, o);
  ASSERT_EQ(p.values_rad.rows(), p.kept_samples);
  EXPECT_LT((p.values_rad - d.values_rad.topRows(p.kept_samples)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_FALSE(p.fit.has_value());
  EXPECT_EQ(p.rms_residual_rad.sum(), 0.0);
}

// A kick up and straight back down: two kicks, the second measured against
// the tape without the first, so the pair's increments cancel and the output
// goes back to the smooth curve.
TEST(Prepare, KickUpAndBackDown) {
  const Eigen::Index n = 91;
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(n, 0.0, 3.0);
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(n, 1);
  for (Eigen::Index i = 0; i < n; ++i) {
    v(i, 0) = 0.3 * std::sin(2.0 * t[i]);
  }
  v(40, 0) += 0.2;  // kick up at 40, back down at 41: two kicks
  PrepareOptions o;
  o.speedup = 2.0;
  const PreparedTrajectory p = prepareTrajectory(t, v, o);
  ASSERT_EQ(p.kicks.size(), 2U);
  EXPECT_EQ(p.kicks[0].kick.sample, 40);
  EXPECT_EQ(p.kicks[1].kick.sample, 41);
  EXPECT_NEAR(p.kicks[0].kick.amplitudeRad(), 0.2, 0.01);
  EXPECT_NEAR(p.kicks[1].kick.amplitudeRad(), -0.2, 0.01);
  EXPECT_EQ(p.kicks[0].output_sample, 21);  // rise from 39 / 2 -> 20 (nearest) to 21
  EXPECT_EQ(p.kicks[1].output_sample, 21);  // rise from 40 / 2 = 20 to 21
  // The two rises overlap in the output: what remains is the smooth curve.
  const Eigen::MatrixXd smooth = p.fit->evaluate(2.0 * p.t_s);
  const double sum = p.kicks[0].kick.amplitudeRad() + p.kicks[1].kick.amplitudeRad();
  EXPECT_NEAR(p.values_rad(30, 0) - smooth(30, 0), sum, 1e-12);
  EXPECT_LT(std::abs(sum), 0.01);
}

// A kick at the last input sample may end one past the last output sample:
// the output has what falls inside it.
TEST(Prepare, KickAtTheEndWritesWhatExists) {
  const Eigen::Index n = 31;
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(n, 0.0, 1.0);
  Eigen::MatrixXd v = (0.1 * t).eval();
  v(30, 0) += 0.2;
  PrepareOptions o;
  o.speedup = 1.0;
  const PreparedTrajectory p = prepareTrajectory(t, v, o);
  ASSERT_EQ(p.kicks.size(), 1U);
  EXPECT_FALSE(p.kicks[0].kick.after_rad.has_value());
  EXPECT_EQ(p.kicks[0].output_sample, 30);
  ASSERT_EQ(p.values_rad.rows(), 31);
  const Eigen::MatrixXd smooth = p.fit->evaluate(p.t_s);
  EXPECT_NEAR(p.values_rad(30, 0) - smooth(30, 0), 0.2, 1e-6);
}

TEST(Prepare, RefusesTooShortAndBadOptions) {
  const Eigen::VectorXd t1 = Eigen::VectorXd::Zero(1);
  EXPECT_THROW((void)prepareTrajectory(t1, Eigen::MatrixXd::Zero(1, 2), {}), PrepareError);
  // Nothing but idle samples.
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(10, 0.0, 0.3);
  try {
    (void)prepareTrajectory(t, Eigen::MatrixXd::Zero(10, 2), {});
    FAIL();
  } catch (const PrepareError& e) {
    EXPECT_EQ(e.sample(), 0);
  }
  Eigen::MatrixXd moving = Eigen::MatrixXd::Zero(10, 1);
  moving.col(0) = t;
  PrepareOptions loop;
  loop.loop = true;  // 0.3 s blend on a 0.3 s output
  EXPECT_THROW((void)prepareTrajectory(t, moving, loop), PrepareError);
  for (auto bad : {&PrepareOptions::speedup, &PrepareOptions::sigma2_s2,
                   &PrepareOptions::kick_threshold_rad}) {
    PrepareOptions o;
    o.*bad = 0.0;
    EXPECT_THROW((void)prepareTrajectory(t, moving, o), PrepareError);
  }
  PrepareOptions k;
  k.kernels = -1;
  EXPECT_THROW((void)prepareTrajectory(t, moving, k), PrepareError);
}

}  // namespace
}  // namespace skillsynth::host::traj
