// The step check (issue 16): the bench's outcome statistics agree between
// MuJoCo steps of 1 ms (the description's) and 0.5 ms. The system is chaotic,
// so single trajectories part after a while; what must agree is what the
// bench reports: drops, swaps and where the balls spend their time, over a
// few conditions and seconds of the shipped tape at alpha = 2.5 (3 s per
// swap, so a run swaps; a few seconds of CPU).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "skillsynth/host/physics/bench_run.hpp"
#include "skillsynth/host/physics/swap_detector.hpp"
#include "skillsynth/host/physics/swap_suite.hpp"
#include "skillsynth/host/recording.hpp"
#include "test_dirs.hpp"

namespace {

namespace physics = skillsynth::host::physics;

const std::string kSource = skillsynth::test::sourceDir();
const std::string kRobot = kSource + "/config/gifu_hand.yaml";
const std::string kTape = kSource + "/config/tapes/" SKILLSYNTH_SWAP_TAPE;
// The placed start is checked on the tape searched for alpha 2.5 (at that
// speed the robust tape drops late in its 6 s runs, where the two steps part:
// docs/physics.md).
const std::string kFastTape = kSource + "/config/tapes/swap_fast.csv";

struct Outcome {
  int runs = 0;
  int drops = 0;
  int swaps = 0;
  double mean_separation_m = 0.0;  ///< of the two centres, over every sample
  double mean_y_m = 0.0;           ///< towards the fingertips
  double mean_z_m = 0.0;           ///< above the palm
  double tracking_rms_rad = 0.0;
};

Outcome outcome(double timestep_s, physics::StartProtocol start, const std::string& tape_path) {
  const physics::BenchModel model = physics::loadBenchModel(kRobot, timestep_s);
  EXPECT_DOUBLE_EQ(model.physics.timestep_s, timestep_s);
  const skillsynth::host::Recording rec = skillsynth::host::readRecording(tape_path);
  const physics::ActuatorTape tape =
      physics::prepareForBench(rec, tape_path, physics::preparedCondition(2.5), model.robot);
  physics::RunOptions options;
  options.start = start;
  options.seconds = 6.0;
  options.stop_after_drop_s = 0.0;  // the same length of trace from every run
  std::vector<physics::Perturbation> suite = physics::nominalSuite();
  for (const physics::Perturbation& p : physics::perturbationSuite(5)) {
    suite.push_back(p);
  }
  Outcome o;
  long samples = 0;
  for (const physics::Perturbation& p : suite) {
    const physics::RunResult r =
        physics::runBench(model, tape, physics::seededConditions(p, 1), options);
    EXPECT_FALSE(r.diverged) << p.name;
    const physics::SwapCount c = physics::countSwaps(r.trace, 0.0);
    ++o.runs;
    o.drops += c.dropped ? 1 : 0;
    o.swaps += c.swaps;
    o.tracking_rms_rad += r.tracking_rms_rad;
    for (const physics::BallSample& s : r.trace) {
      if (s.t_s < 0.0 || (c.dropped && s.t_s >= c.drop_t_s)) {
        continue;
      }
      o.mean_separation_m += std::hypot(s.a[0] - s.b[0], s.a[1] - s.b[1], s.a[2] - s.b[2]);
      o.mean_y_m += 0.5 * (s.a[1] + s.b[1]);
      o.mean_z_m += 0.5 * (s.a[2] + s.b[2]);
      ++samples;
    }
  }
  if (samples > 0) {
    o.mean_separation_m /= static_cast<double>(samples);
    o.mean_y_m /= static_cast<double>(samples);
    o.mean_z_m /= static_cast<double>(samples);
  }
  o.tracking_rms_rad /= o.runs;
  return o;
}

void expectAgreement(physics::StartProtocol start, const std::string& tape) {
  const Outcome coarse = outcome(0.001, start, tape);
  const Outcome fine = outcome(0.0005, start, tape);
  std::printf(
      "step check (%s start) over %d runs of 6 s: 1 ms: %d drops, %d swaps, separation %.1f mm, "
      "y %.1f mm, z %.1f mm, tracking %.2f mrad; 0.5 ms: %d drops, %d swaps, separation "
      "%.1f mm, y %.1f mm, z %.1f mm, tracking %.2f mrad\n",
      physics::toString(start), coarse.runs, coarse.drops, coarse.swaps,
      coarse.mean_separation_m * 1e3, coarse.mean_y_m * 1e3, coarse.mean_z_m * 1e3,
      coarse.tracking_rms_rad * 1e3, fine.drops, fine.swaps, fine.mean_separation_m * 1e3,
      fine.mean_y_m * 1e3, fine.mean_z_m * 1e3, fine.tracking_rms_rad * 1e3);
  EXPECT_LE(std::abs(coarse.drops - fine.drops), 1);
  EXPECT_LE(std::abs(coarse.swaps - fine.swaps), 1);
  EXPECT_NEAR(coarse.mean_separation_m, fine.mean_separation_m, 3e-3);
  EXPECT_NEAR(coarse.mean_y_m, fine.mean_y_m, 3e-3);
  EXPECT_NEAR(coarse.mean_z_m, fine.mean_z_m, 2e-3);
  // The PD tracks the same tape through the same motor model either way.
  EXPECT_NEAR(coarse.tracking_rms_rad, fine.tracking_rms_rad, 0.15 * coarse.tracking_rms_rad);
}

TEST(PhysicsStepCheck, OutcomeStatisticsAgreeBetweenOneAndHalfAMillisecond) {
  expectAgreement(physics::StartProtocol::kRest, kTape);
}

TEST(PhysicsStepCheck, OutcomeStatisticsAgreeWithThePlacedStart) {
  expectAgreement(physics::StartProtocol::kPlaced, kFastTape);
}

TEST(PhysicsStepCheck, AStepThatDoesNotDivideThePeriodIsRefused) {
  EXPECT_THROW((void)physics::loadBenchModel(kRobot, 0.0003), std::invalid_argument);
}

}  // namespace
