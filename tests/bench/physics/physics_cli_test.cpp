// The physics bench as a user runs it: skillsynth-rt on --hal mujoco, and
// `skillsynth swap-bench` in its short form (one condition, a few seconds of
// simulated time), its JSON and trace interface, and its bad-input exits.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "../../support/cli_fixture.hpp"
#include "skillsynth/host/recording.hpp"
#include "test_dirs.hpp"

namespace {

using skillsynth::test::CommandResult;

class PhysicsCli : public skillsynth::test::CliFixture {
 protected:
  PhysicsCli() : CliFixture("skillsynth_physics_cli") {}
  CommandResult runRt(const std::string& args) const {
    const std::string err = path("rt.err");
    const std::string cmd = std::string(skillsynth::test::rtProgram()) + " " + args + " >'" +
                            path("rt.out") + "' 2>'" + err + "'";
    const int raw = std::system(cmd.c_str());
    CommandResult r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    std::ifstream e(err);
    std::stringstream s;
    s << e.rdbuf();
    r.err = s.str();
    std::ifstream o(path("rt.out"));
    std::stringstream so;
    so << o.rdbuf();
    r.out = so.str();
    return r;
  }
};

TEST_F(PhysicsCli, SkillsynthRtRunsTheControllerAgainstTheMujocoHand) {
  const CommandResult r = runRt(
      "--robot config/gifu_hand.yaml --hal mujoco --mujoco-model config/gifu_hand_mujoco.xml "
      "--source reference --reference sine --interpolation linear --duration 3 --free-run "
      "--allow-non-rt --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("hal"), "mujoco");
  EXPECT_EQ(j.at("cycles").get<std::uint64_t>(), 1500U);
  EXPECT_EQ(j.at("safety_state"), "ENABLED");
  EXPECT_EQ(j.at("fault"), "none");
  EXPECT_TRUE(j.at("final_outputs_safe").get<bool>());
  ASSERT_EQ(j.at("tracking").size(), 16U);
  for (const auto& joint : j.at("tracking")) {
    // A 0.2 rad, 0.5 Hz sine through the PD and the motor model, with the
    // trial's armature: a few degrees at most, and not zero.
    EXPECT_GT(joint.at("rms_rad").get<double>(), 1e-4) << joint.at("joint");
    EXPECT_LT(joint.at("max_deg").get<double>(), 5.0) << joint.at("joint");
  }
}

TEST_F(PhysicsCli, SkillsynthRtNamesAMissingModel) {
  const CommandResult r = runRt("--hal mujoco --mujoco-model " + path("none.xml") +
                                " --source reference --free-run --duration 1 --allow-non-rt");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("none.xml"), std::string::npos) << r.err;
}

TEST_F(PhysicsCli, SwapBenchShortFormJsonAndTrace) {
  ASSERT_EQ(run("synth-demo -o " + path("demo.csv")).status, 0);
  const CommandResult r =
      run("swap-bench " + path("demo.csv") + " --speedup 2.5 --nominal --seconds 3 --trace " +
          path("trace.csv") + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("swaps"));
  ASSERT_TRUE(j.contains("drops"));
  ASSERT_EQ(j.at("conditions").size(), 1U);
  const auto& c = j.at("conditions").at(0);
  EXPECT_EQ(c.at("condition"), "speedup_2.5");
  EXPECT_EQ(c.at("runs"), 1);
  EXPECT_EQ(c.at("swaps"), j.at("swaps"));
  EXPECT_GT(j.at("simulated_s").get<double>(), 1.0);
  // A run names the actuator of its fault, and none without one.
  const auto& run0 = c.at("per_run").at(0);
  EXPECT_EQ(run0.at("fault_actuator").is_null(), run0.at("fault") == "none") << run0;
  // The trace: t,a_x..b_z in the palm frame at 100 Hz from the tape's start.
  std::ifstream in(path("trace.csv"));
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,a_x,a_y,a_z,b_x,b_y,b_z");
  std::string first;
  std::string second;
  std::getline(in, first);
  std::getline(in, second);
  double t0 = 0;
  double t1 = 0;
  double v[6] = {};
  ASSERT_EQ(std::sscanf(first.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf", &t0, &v[0], &v[1], &v[2],
                        &v[3], &v[4], &v[5]),
            7);
  ASSERT_EQ(std::sscanf(second.c_str(), "%lf", &t1), 1);
  EXPECT_NEAR(t1 - t0, 0.01, 1e-6);
  EXPECT_GE(t0, 0.0);
  // Both balls on the hand at the start, a ball's radius (12.5 mm) above
  // the palm or resting higher on the fingers, and not inside each other.
  EXPECT_GT(v[2], 0.010);
  EXPECT_GT(v[5], 0.010);
  EXPECT_GT(std::hypot(v[0] - v[3], v[1] - v[4], v[2] - v[5]), 0.024);
}

TEST_F(PhysicsCli, SwapBenchAblatesTheKicksAtASpeedUp) {
  ASSERT_EQ(run("synth-demo -o " + path("demo.csv")).status, 0);
  const CommandResult r = run("swap-bench " + path("demo.csv") +
                              " --speedup 2.5 --ablate-kicks --nominal --seconds 2 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("conditions").size(), 2U);
  EXPECT_EQ(j.at("conditions").at(0).at("condition"), "speedup_2.5");
  EXPECT_EQ(j.at("conditions").at(1).at("condition"), "speedup_2.5_no_kicks");
  // The demo's kicks (8 deg) are above prepare's 4.5 deg: found in both,
  // kept in one.
  const auto& found = j.at("conditions").at(0).at("kicks_found");
  EXPECT_FALSE(found.empty());
  EXPECT_EQ(j.at("conditions").at(0).at("kicks_kept").get<std::size_t>(), found.size());
  EXPECT_EQ(j.at("conditions").at(1).at("kicks_found").size(), found.size());
  EXPECT_EQ(j.at("conditions").at(1).at("kicks_kept").get<std::size_t>(), 0U);
  EXPECT_EQ(run("swap-bench " + path("demo.csv") + " --ablate-kicks --nominal --seconds 2").status,
            2);  // needs --speedup
}

TEST_F(PhysicsCli, SwapBenchKickThresholdFindsASearchedTapesSmallKicks) {
  // swap_fast.csv's kicks (ring 2.6, little 3.7 deg; index and middle 1.0 and
  // 1.3 deg, no faster than the motion itself) are under the study's 4.5 deg:
  // prepare finds none, so there is nothing to ablate. At 2 deg it finds the
  // ring's and the little finger's, and nothing else.
  const std::string tape =
      std::string(skillsynth::test::sourceDir()) + "/config/tapes/swap_fast.csv";
  const CommandResult at_study =
      run("swap-bench " + tape + " --speedup 2.5 --ablate-kicks --nominal --seconds 1 --json");
  ASSERT_EQ(at_study.status, 0) << at_study.err;
  const auto s = nlohmann::json::parse(at_study.out);
  EXPECT_DOUBLE_EQ(s.at("kick_threshold_deg").get<double>(), 4.5);
  EXPECT_TRUE(s.at("conditions").at(0).at("kicks_found").empty());
  const CommandResult low = run("swap-bench " + tape +
                                " --speedup 2.5 --ablate-kicks --kick-threshold-deg 2 --nominal "
                                "--seconds 1 --json");
  ASSERT_EQ(low.status, 0) << low.err;
  const auto l = nlohmann::json::parse(low.out);
  const auto& kicks = l.at("conditions").at(0).at("kicks_found");
  ASSERT_EQ(kicks.size(), 2U);
  EXPECT_EQ(kicks.at(0).at("joint"), "ring_prox_deg");
  EXPECT_NEAR(kicks.at(0).at("amplitude_deg").get<double>(), 2.6, 0.1);
  EXPECT_EQ(kicks.at(1).at("joint"), "little_prox_deg");
  EXPECT_NEAR(kicks.at(1).at("amplitude_deg").get<double>(), 3.7, 0.1);
  EXPECT_EQ(l.at("conditions").at(0).at("kicks_kept").get<std::size_t>(), 2U);
  EXPECT_EQ(l.at("conditions").at(1).at("kicks_kept").get<std::size_t>(), 0U);
  EXPECT_EQ(run("swap-bench " + tape + " --speedup 2.5 --kick-threshold-deg 0 --nominal").status,
            2);
}

TEST_F(PhysicsCli, SwapBenchPlaysASwapImproveTapeWithItsOwnPrepareOptions) {
  // swap_faster.csv with the smoothing and loop blend of its swap-improve
  // comment, from the rest start it was judged from: the bench plays what
  // swap-improve played, one swap per 1.2 s loop (the unit test of the tape
  // asserts the same run through the library).
  const std::string tape =
      std::string(skillsynth::test::sourceDir()) + "/config/tapes/swap_faster.csv";
  const std::string prepared =
      " --speedup 6.284 --sigma2 0.2397 --kernels-per-s 7.986 --loop-blend 0.2257";
  const CommandResult r =
      run("swap-bench " + tape + prepared + " --nominal --seconds 12 --start-protocol rest --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j.at("prepare").at("sigma2_s2").get<double>(), 0.2397);
  EXPECT_DOUBLE_EQ(j.at("prepare").at("kernels_per_s").get<double>(), 7.986);
  EXPECT_DOUBLE_EQ(j.at("prepare").at("loop_blend_s").get<double>(), 0.2257);
  EXPECT_EQ(j.at("drops").get<int>(), 0);
  EXPECT_GE(j.at("swaps").get<int>(), 8);
  EXPECT_LE(j.at("swaps").get<int>(), 10);
  const auto& run0 = j.at("conditions").at(0).at("per_run").at(0);
  EXPECT_NEAR(run0.at("mean_swap_period_s").get<double>(), 1.2, 0.1);
  // Without them, the study's defaults (and another tape).
  const CommandResult d =
      run("swap-bench " + tape + " --speedup 6.284 --nominal --seconds 1 --json");
  ASSERT_EQ(d.status, 0) << d.err;
  const auto jd = nlohmann::json::parse(d.out);
  EXPECT_DOUBLE_EQ(jd.at("prepare").at("sigma2_s2").get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(jd.at("prepare").at("loop_blend_s").get<double>(), 0.3);
  EXPECT_EQ(run("swap-bench " + tape + " --speedup 6 --loop-blend 0.9 --nominal").status, 2);
  EXPECT_EQ(run("swap-bench " + tape + " --speedup 6 --sigma2 0 --nominal").status, 2);
  EXPECT_EQ(run("swap-bench " + tape + " --speedup 6 --kernels-per-s 40 --nominal").status, 2);
}

TEST_F(PhysicsCli, ShippedTapeIsAKeyframeTapeThatSwaps) {
  const std::string tape =
      std::string(skillsynth::test::sourceDir()) + "/config/tapes/" + SKILLSYNTH_SWAP_TAPE;
  const skillsynth::host::Recording rec = skillsynth::host::readRecording(tape);
  EXPECT_EQ(rec.sampleCount(), 225U);  // 7.5 s at 30 Hz
  EXPECT_EQ(rec.jointCount(), 16U);
  // The bench's short form: the nominal condition, the tape prepared with
  // kicks at alpha = 2.5 (3 s per swap), 12 s: swaps and no drop.
  const CommandResult r =
      run("swap-bench " + tape + " --speedup 2.5 --nominal --seconds 12 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("conditions").size(), 1U);
  EXPECT_EQ(j.at("drops").get<int>(), 0);
  EXPECT_GE(j.at("swaps").get<int>(), 2);
}

TEST_F(PhysicsCli, SwapBenchStartProtocolsAndTargetBFigures) {
  // The shipped tape from its first posture with the balls placed in it, and
  // the streak and window figures per run (target B), 12 s of the nominal.
  const std::string tape =
      std::string(skillsynth::test::sourceDir()) + "/config/tapes/" + SKILLSYNTH_SWAP_TAPE;
  const CommandResult r =
      run("swap-bench " + tape +
          " --speedup 2.5 --nominal --seconds 12 --start-protocol placed --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("start_protocol"), "placed");
  const auto& run0 = j.at("conditions").at(0).at("per_run").at(0);
  EXPECT_FALSE(run0.at("dropped").get<bool>());
  EXPECT_TRUE(run0.at("placement").at("resting").get<bool>());
  const int swaps = run0.at("swaps").get<int>();
  EXPECT_GE(swaps, 3);
  // 12 s is shorter than the 60 s window: the whole run is the window.
  EXPECT_EQ(run0.at("busiest_window").at("swaps").get<int>(), swaps);
  EXPECT_DOUBLE_EQ(run0.at("busiest_window").at("window_s").get<double>(), 12.0);
  EXPECT_EQ(run0.at("swaps_first_60s").get<int>(), swaps);
  EXPECT_EQ(run0.at("longest_streak").at("swaps").get<int>(), swaps);  // a swap every 3 s
  EXPECT_NEAR(run0.at("longest_streak").at("max_gap_s").get<double>(), 4.5, 1e-9);
  for (const auto& v : run0.at("start_speed_mps")) {
    EXPECT_LT(v.get<double>(), 1e-3);
  }
  const CommandResult rest = run(
      "swap-bench " + tape + " --speedup 2.5 --nominal --seconds 1 --start-protocol rest --json");
  ASSERT_EQ(rest.status, 0) << rest.err;
  const auto jr = nlohmann::json::parse(rest.out);
  EXPECT_EQ(jr.at("start_protocol"), "rest");
  EXPECT_TRUE(jr.at("conditions").at(0).at("per_run").at(0).at("placement").is_null());
  EXPECT_EQ(run("swap-bench " + tape + " --nominal --seconds 1 --start-protocol thrown").status, 2);
}

TEST_F(PhysicsCli, SwapBenchRefusesBadInput) {
  const CommandResult missing = run("swap-bench " + path("none.csv") + " --nominal --seconds 1");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("none.csv"), std::string::npos) << missing.err;
  const std::string bad = write("bad.csv", "t,index_prox_deg,wrist_deg\n0,1,2\n0.0333,1,2\n");
  const CommandResult unknown = run("swap-bench " + bad + " --nominal --seconds 1");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("wrist_deg"), std::string::npos) << unknown.err;
  EXPECT_EQ(run("swap-bench " + bad + " --suite 99").status, 2);
}

TEST_F(PhysicsCli, SwapSearchWritesAThirtyHertzTapeThatCanBeResumed) {
  // One CMA-ES generation of four, each candidate on one condition of the
  // suite of two, then the mean on all three (a few simulated seconds each).
  const CommandResult r =
      run("swap-search -o " + path("tape.csv") +
          " --budget 4 --population 4 --suite 2 --per-eval 1 --periods 0.2 --validate-periods "
          "0.2 --seed 3 --json");
  ASSERT_TRUE(r.status == 0 || r.status == 1) << r.err;  // 1: no clean swap in one generation
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("evaluations").get<long>(), 4);
  EXPECT_EQ(j.at("generations").get<int>(), 1);
  EXPECT_EQ(j.at("validation_runs").get<int>(), 3);
  EXPECT_EQ(j.at("found").get<bool>(), r.status == 0);
  EXPECT_NE(r.err.find("swap-search: start; validated:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("swap-search: generation 1, 4/4 evaluations"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("on nominal; validated:"), std::string::npos) << r.err;
  const skillsynth::host::Recording tape = skillsynth::host::readRecording(path("tape.csv"));
  EXPECT_EQ(tape.sampleCount(), 225U);
  EXPECT_EQ(tape.jointCount(), 16U);
  EXPECT_NEAR(tape.t_s[1] - tape.t_s[0], 1.0 / 30.0, 1e-9);
  // Budget 0: the start (the tape's parameters) is only played.
  const CommandResult again =
      run("swap-search -o " + path("again.csv") + " --from " + path("tape.csv") +
          " --budget 0 --suite 0 --periods 0.2 "
          "--validate-periods 0.2 --json");
  ASSERT_TRUE(again.status == 0 || again.status == 1) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out).at("validation_runs").get<int>(), 1);
  EXPECT_EQ(run("swap-search -o " + path("x.csv") + " --from " + path("none.csv")).status, 2);
  EXPECT_EQ(run("swap-search -o " + path("x.csv") + " --per-eval 0").status, 2);
}

TEST_F(PhysicsCli, SwapImproveSearchesThePreparedTapeAndJudgesAHeldOutSuite) {
  const std::string tape =
      std::string(skillsynth::test::sourceDir()) + "/config/tapes/" + SKILLSYNTH_SWAP_TAPE;
  const CommandResult r = run("swap-improve " + tape + " -o " + path("improved.csv") +
                              " --budget 2 --population 2 --suite 1 --per-eval 1 --seconds 1 "
                              "--validate-seconds 1 --holdout-seeds 1 --holdout-seconds 1 "
                              "--alpha 2 --validate-best-draw --weight balls_shifted_x=3 "
                              "--weight nominal=0.5 --json");
  ASSERT_TRUE(r.status == 0 || r.status == 1) << r.err;  // 1: a drop on the held-out suite
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("evaluations").get<long>(), 2);
  EXPECT_TRUE(j.at("validate_best_draw").get<bool>());
  EXPECT_EQ(j.at("weights"), nlohmann::json({{"balls_shifted_x", 3.0}, {"nominal", 0.5}}));
  // The one generation is the last, so its mean and its best draw are validated.
  EXPECT_NE(r.err.find("; best draw (f "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(") validated "), std::string::npos) << r.err;
  EXPECT_GE(j.at("alpha").get<double>(), 1.0);
  EXPECT_NEAR(j.at("tape_period_s").get<double>(), 7.5 / j.at("alpha").get<double>(), 1e-9);
  EXPECT_EQ(j.at("holdout").at("runs").get<int>(), 2);  // nominal + the other suite's one
  EXPECT_EQ(j.at("training").at("runs").get<int>(), 2);
  EXPECT_EQ(j.at("holdout_clean").get<bool>(), r.status == 0);
  EXPECT_EQ(j.at("kicks").size(), 4U);
  EXPECT_NE(r.err.find("swap-improve: start alpha 2.00"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("swap-improve: generation 1, 2/2 evaluations"), std::string::npos) << r.err;
  const skillsynth::host::Recording out = skillsynth::host::readRecording(path("improved.csv"));
  EXPECT_EQ(out.jointCount(), 16U);
  EXPECT_GT(out.sampleCount(), 10U);
  // Bad input: a tape without keyframe parameters, named; a start above the box.
  const CommandResult bad = run("swap-improve " + path("none.csv") + " -o " + path("x.csv"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("none.csv"), std::string::npos) << bad.err;
  EXPECT_EQ(
      run("swap-improve " + tape + " -o " + path("x.csv") + " --alpha 5 --max-alpha 3").status, 2);
  // A weight for a condition the training suite of one does not have, and a
  // weight that is not positive: refused before any run, the option named.
  const CommandResult unknown =
      run("swap-improve " + tape + " -o " + path("x.csv") + " --suite 1 --weight ball_styrofoam=3");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("--weight 'ball_styrofoam=3': 'ball_styrofoam' is not the nominal"),
            std::string::npos)
      << unknown.err;
  const CommandResult zero =
      run("swap-improve " + tape + " -o " + path("x.csv") + " --weight nominal=0");
  EXPECT_EQ(zero.status, 2);
  EXPECT_NE(zero.err.find("--weight 'nominal=0': the weight '0' must be a positive number"),
            std::string::npos)
      << zero.err;
  const CommandResult help = run("swap-improve --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("--weight"), std::string::npos);
}

TEST_F(PhysicsCli, SwapImproveRaisesTheSpeedUpInStagesWithTheKeyframesFree) {
  const std::string tape =
      std::string(skillsynth::test::sourceDir()) + "/config/tapes/" + SKILLSYNTH_SWAP_TAPE;
  const CommandResult r =
      run("swap-improve " + tape + " -o " + path("staged.csv") + " --keyframes-out " +
          path("staged_keyframes.csv") +
          " --alpha 2.5 --loop-blend 0.1 --free-keyframes --stages 3,4 --stage-budget 2 "
          "--budget 4 --population 2 --suite 1 --per-eval 1 --seconds 2 --validate-seconds 4 "
          "--holdout-seeds 1 --holdout-seconds 2 --stage-slack 0 --json");
  ASSERT_TRUE(r.status == 0 || r.status == 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.at("free_keyframes").get<bool>());
  EXPECT_EQ(j.at("training_start").at("runs").get<int>(), 2);
  const auto& stages = j.at("stages");
  ASSERT_GE(stages.size(), 1U);
  EXPECT_DOUBLE_EQ(stages[0].at("alpha").get<double>(), 3.0);
  EXPECT_NEAR(stages[0].at("tape_period_s").get<double>(), 2.5, 1e-9);
  // The result is the start or a kept stage, never a stage that was not kept.
  double kept = 2.5;
  for (const auto& s : stages) {
    if (s.at("kept").get<bool>()) {
      kept = s.at("alpha").get<double>();
    }
  }
  EXPECT_NEAR(j.at("alpha").get<double>(), kept, 0.5);
  EXPECT_GE(j.at("alpha").get<double>(), kept - 1e-9);
  EXPECT_NE(r.err.find("swap-improve: stage alpha 3.00 (tape period 2.50 s)"), std::string::npos)
      << r.err;
  const skillsynth::host::Recording k =
      skillsynth::host::readRecording(path("staged_keyframes.csv"));
  EXPECT_EQ(k.sampleCount(), 225U);  // the 7.5 s keyframe tape, before prepare
  // A stage not above the start is refused.
  EXPECT_EQ(run("swap-improve " + tape + " -o " + path("x.csv") + " --alpha 2.5 --stages 2").status,
            2);
}

// --no-kicks (session 12): swap_placed_faster.csv judged without its kicks;
// the JSON and the keyframe tape carry the tape's own kicks, and the tape
// says 'kicks off' after its preparation.
TEST_F(PhysicsCli, SwapImproveWithoutKicksWritesATapeThatSaysSo) {
  const std::string tape =
      std::string(skillsynth::test::sourceDir()) + "/config/tapes/swap_placed_faster.csv";
  const CommandResult r = run(
      "swap-improve " + tape + " -o " + path("nk.csv") + " --keyframes-out " + path("nk_kf.csv") +
      " --no-kicks --alpha 7.2618865958081216 --sigma2 0.1054083451296467 --kernels-per-s "
      "8.1566788301464861 --loop-blend 0.099361584077515719 --budget 0 --suite 1 "
      "--validate-seconds 1 --holdout-seeds 1 --holdout-seconds 2 --json");
  ASSERT_TRUE(r.status == 0 || r.status == 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.at("no_kicks").get<bool>());
  EXPECT_DOUBLE_EQ(j.at("alpha").get<double>(), 7.2618865958081216);
  // The little finger's kick, 6.83 deg at 0.898 of the period: not searched.
  EXPECT_NEAR(j.at("kicks").at(3).at("amplitude_rad").get<double>(), 0.119199, 1e-6);
  EXPECT_NEAR(j.at("kicks").at(3).at("instant").get<double>(), 0.898119, 1e-6);
  EXPECT_EQ(j.at("holdout").at("runs").get<int>(), 2);
  const skillsynth::host::Recording k = skillsynth::host::readRecording(path("nk_kf.csv"));
  bool off = false;
  for (const std::string& c : k.comments) {
    off = off || (c.rfind("swap-improve: alpha 7.2618865958081216,", 0) == 0 &&
                  c.find(" s, kicks off, kicks (rad @ period share) 0.0693809@0.112397") !=
                      std::string::npos);
  }
  EXPECT_TRUE(off);
  // The prepared output says so too: prepare's summary line.
  EXPECT_NE(skillsynth::host::formatRecording(skillsynth::host::readRecording(path("nk.csv")))
                .find("kick(s) not superimposed"),
            std::string::npos);
}

TEST_F(PhysicsCli, SwapBenchPlaysTheImprovedPreparation) {
  // swap_faster.csv's line: alpha 6.284, sigma2 0.2397 s^2, 7.986 kernels/s,
  // loop blend 0.2257 s.
  const std::string tape =
      std::string(skillsynth::test::sourceDir()) + "/config/tapes/swap_faster.csv";
  const CommandResult r =
      run("swap-bench " + tape + " --improved --ablate-kicks --nominal --seconds 2 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.at("prepare").at("improved").get<bool>());
  EXPECT_DOUBLE_EQ(j.at("prepare").at("sigma2_s2").get<double>(), 0.2397);
  EXPECT_DOUBLE_EQ(j.at("prepare").at("loop_blend_s").get<double>(), 0.2257);
  ASSERT_EQ(j.at("conditions").size(), 2U);
  EXPECT_EQ(j.at("conditions").at(0).at("condition"), "speedup_6.284");
  EXPECT_EQ(j.at("conditions").at(1).at("condition"), "speedup_6.284_no_kicks");
  // --speedup and --loop-blend override the tape's, the rest is kept.
  const CommandResult at3 =
      run("swap-bench " + tape +
          " --improved --speedup 3 --loop-blend 0.1 --nominal --seconds 1 --json");
  ASSERT_EQ(at3.status, 0) << at3.err;
  const auto j3 = nlohmann::json::parse(at3.out);
  EXPECT_EQ(j3.at("conditions").at(0).at("condition"), "speedup_3");
  EXPECT_DOUBLE_EQ(j3.at("prepare").at("loop_blend_s").get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(j3.at("prepare").at("kernels_per_s").get<double>(), 7.986);
  // A tape without the line, named.
  const std::string plain =
      std::string(skillsynth::test::sourceDir()) + "/config/tapes/swap_fast.csv";
  const CommandResult none = run("swap-bench " + plain + " --improved --nominal --seconds 1");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("swap_fast.csv: no '# swap-improve:' line"), std::string::npos)
      << none.err;
}

// A tape whose line says "kicks off" (swap-improve --no-kicks) was judged
// without its kicks: --improved plays that condition alone, and
// --ablate-kicks adds the same with kicks, the same samples as before.
TEST_F(PhysicsCli, SwapBenchPlaysAKicksOffTapeWithoutItsKicks) {
  std::ifstream in(std::string(skillsynth::test::sourceDir()) + "/config/tapes/swap_faster.csv");
  std::stringstream read;
  read << in.rdbuf();
  std::string text = read.str();
  const std::string blend = "loop blend 0.2257 s";
  ASSERT_NE(text.find(blend), std::string::npos);
  text.replace(text.find(blend), blend.size(), blend + ", kicks off");
  const std::string tape = write("kicks_off.csv", text);
  const CommandResult off = run("swap-bench " + tape + " --improved --nominal --seconds 2 --json");
  ASSERT_EQ(off.status, 0) << off.err;
  const auto j = nlohmann::json::parse(off.out);
  ASSERT_EQ(j.at("conditions").size(), 1U);
  EXPECT_EQ(j.at("conditions").at(0).at("condition"), "speedup_6.284_no_kicks");
  EXPECT_EQ(j.at("conditions").at(0).at("kicks_kept").get<std::size_t>(), 0U);
  const CommandResult both =
      run("swap-bench " + tape + " --improved --ablate-kicks --nominal --seconds 2 --json");
  ASSERT_EQ(both.status, 0) << both.err;
  const auto b = nlohmann::json::parse(both.out);
  ASSERT_EQ(b.at("conditions").size(), 2U);
  EXPECT_EQ(b.at("conditions").at(0).at("condition"), "speedup_6.284");
  EXPECT_GT(b.at("conditions").at(0).at("kicks_kept").get<std::size_t>(), 0U);
  EXPECT_EQ(b.at("conditions").at(1).at("condition"), "speedup_6.284_no_kicks");
  EXPECT_EQ(b.at("conditions").at(1).at("swaps"), j.at("conditions").at(0).at("swaps"));
  EXPECT_EQ(b.at("conditions").at(1).at("tracking_rms_rad"),
            j.at("conditions").at(0).at("tracking_rms_rad"));
}

// The soft start (session 13): --lead-in-s/--lead-in-from play every run with
// it, the JSON says so, a tape whose line carries one plays it with
// --improved (given options override it), and swap-improve writes it there.
TEST_F(PhysicsCli, SwapBenchPlaysALeadInAndATapeCarriesIt) {
  const std::string shipped =
      std::string(skillsynth::test::sourceDir()) + "/config/tapes/swap_placed_sub1s.csv";
  const CommandResult plain =
      run("swap-bench " + shipped + " --improved --nominal --seconds 6 --json");
  ASSERT_EQ(plain.status, 0) << plain.err;
  const auto p = nlohmann::json::parse(plain.out);
  EXPECT_TRUE(p.at("lead_in").is_null());
  const CommandResult soft = run("swap-bench " + shipped +
                                 " --improved --nominal --seconds 6 --lead-in-s 3 "
                                 "--lead-in-from 0.5 --json");
  ASSERT_EQ(soft.status, 0) << soft.err;
  const auto j = nlohmann::json::parse(soft.out);
  EXPECT_EQ(j.at("lead_in").at("seconds").get<double>(), 3.0);
  EXPECT_EQ(j.at("lead_in").at("from_rate").get<double>(), 0.5);
  EXPECT_EQ(j.at("lead_in").at("lag_s").get<double>(), 0.75);
  // 0.75 s behind after the ramp: the swaps at 1.26, 2.19, ... 5.93 s come
  // at 1.99, ... 5.74 s (measured), one fewer in 6 s.
  const auto& pc = p.at("conditions").at(0);
  const auto& jc = j.at("conditions").at(0);
  EXPECT_EQ(pc.at("swaps").get<int>(), 6);
  EXPECT_EQ(jc.at("swaps").get<int>(), 5);
  EXPECT_NEAR(pc.at("per_run").at(0).at("first_swap_t_s").get<double>(), 1.26, 1e-9);
  EXPECT_NEAR(jc.at("per_run").at(0).at("first_swap_t_s").get<double>(), 1.99, 1e-9);
  EXPECT_NEAR(jc.at("per_run").at(0).at("last_swap_t_s").get<double>(),
              pc.at("per_run").at(0).at("last_swap_t_s").get<double>() - 0.19, 1e-9);

  // The same lead-in from the tape's line.
  std::ifstream in(shipped);
  std::stringstream read;
  read << in.rdbuf();
  std::string text = read.str();
  const std::string off = "s, kicks off";
  ASSERT_NE(text.find(off), std::string::npos);
  text.replace(text.find(off), off.size(), off + ", lead-in 3 s from 0.5");
  const std::string tape = write("soft.csv", text);
  const CommandResult line = run("swap-bench " + tape + " --improved --nominal --seconds 6 --json");
  ASSERT_EQ(line.status, 0) << line.err;
  const auto l = nlohmann::json::parse(line.out);
  EXPECT_EQ(l.at("lead_in"), j.at("lead_in"));
  EXPECT_EQ(l.at("conditions").at(0).at("tracking_rms_rad"), jc.at("tracking_rms_rad"));
  // --lead-in-from 1 plays it without.
  const CommandResult none =
      run("swap-bench " + tape + " --improved --nominal --seconds 6 --lead-in-from 1 --json");
  ASSERT_EQ(none.status, 0) << none.err;
  const auto n = nlohmann::json::parse(none.out);
  EXPECT_TRUE(n.at("lead_in").is_null());
  EXPECT_EQ(n.at("conditions").at(0).at("tracking_rms_rad"), pc.at("tracking_rms_rad"));

  const CommandResult bad =
      run("swap-bench " + shipped + " --improved --nominal --seconds 1 --lead-in-from 0");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--lead-in-s / --lead-in-from: lead-in from rate: "), std::string::npos)
      << bad.err;
  text.replace(text.find("lead-in 3 s"), 11, "lead-in 3");
  const CommandResult malformed =
      run("swap-bench " + write("malformed.csv", text) + " --improved --nominal --seconds 1");
  EXPECT_EQ(malformed.status, 2);
  EXPECT_NE(malformed.err.find("malformed.csv: '# swap-improve:' line: lead-in: "),
            std::string::npos)
      << malformed.err;
}

TEST_F(PhysicsCli, SwapImproveWritesItsLeadInIntoTheTapeLine) {
  const std::string tape =
      std::string(skillsynth::test::sourceDir()) + "/config/tapes/swap_placed_sub1s.csv";
  const CommandResult r =
      run("swap-improve " + tape + " -o " + path("soft.csv") + " --keyframes-out " +
          path("soft_kf.csv") +
          " --no-kicks --alpha 8.0867158942232589 --sigma2 0.16853870973393617 --kernels-per-s "
          "8.1751641799123522 --loop-blend 0.097654752270895845 --budget 0 --suite 1 "
          "--validate-seconds 1 --holdout-seeds 1 --holdout-seconds 2 --lead-in-s 2 --lead-in-from "
          "0.5 --json");
  ASSERT_TRUE(r.status == 0 || r.status == 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("lead_in").at("seconds").get<double>(), 2.0);
  EXPECT_EQ(j.at("lead_in").at("from_rate").get<double>(), 0.5);
  const skillsynth::host::Recording k = skillsynth::host::readRecording(path("soft_kf.csv"));
  bool carried = false;
  for (const std::string& c : k.comments) {
    carried =
        carried || (c.rfind("swap-improve: alpha 8.08671589422325", 0) == 0 &&
                    c.find(" s, kicks off, lead-in 2 s from 0.5, kicks (") != std::string::npos);
  }
  EXPECT_TRUE(carried) << skillsynth::host::formatRecording(k).substr(0, 2000);
  const CommandResult bad = run("swap-improve " + tape + " -o " + path("x.csv") +
                                " --budget 0 --suite 1 --lead-in-s 2 --lead-in-from 0");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("lead-in from rate"), std::string::npos) << bad.err;
}

// --held-out plays swap-improve's held-out suite, so a judgement's runs can be
// read one by one: its balls_shifted_x moves the pair -2.4 mm where the
// training suite's moves it +4 mm, and the placement needs other tries.
TEST_F(PhysicsCli, SwapBenchPlaysTheHeldOutSuite) {
  const std::string tape =
      std::string(skillsynth::test::sourceDir()) + "/config/tapes/swap_placed_faster.csv";
  const auto play = [&](const std::string& extra) {
    const CommandResult r = run("swap-bench " + tape +
                                " --improved --suite 1 --seeds 1 --seconds 1 " + extra + " --json");
    EXPECT_EQ(r.status, 0) << r.err;
    return nlohmann::json::parse(r.out);
  };
  const auto training = play("");
  const auto held_out = play("--held-out");
  EXPECT_FALSE(training.at("held_out").get<bool>());
  EXPECT_TRUE(held_out.at("held_out").get<bool>());
  const auto& t = training.at("conditions").at(0).at("per_run").at(0);
  const auto& h = held_out.at("conditions").at(0).at("per_run").at(0);
  EXPECT_EQ(t.at("perturbation"), "balls_shifted_x");
  EXPECT_EQ(h.at("perturbation"), "balls_shifted_x");
  // The run's own conditions in numbers: the shift, plus the seed's jitter of
  // the start (seed 1: ball a +0.99 mm in x, b -0.666 mm in y).
  EXPECT_EQ(t.at("conditions"), "balls a +4.99 mm x, b +4 mm x, b -0.666 mm y");
  EXPECT_EQ(h.at("conditions"), "balls a -1.41 mm x, b -2.4 mm x, b -0.666 mm y");
  // Measured: 4 tries (shifted 4 mm) on the training suite, 10 (10 mm) held out.
  EXPECT_EQ(t.at("placement").at("tries").get<int>(), 4);
  EXPECT_EQ(h.at("placement").at("tries").get<int>(), 10);
  EXPECT_EQ(run("swap-bench " + tape + " --improved --held-out --nominal --seconds 1").status, 2);
}

// --first-seed runs seeds the tape was not chosen on: swap_placed_a.csv keeps
// the large metal pair in seed 1 and loses it in seed 10, over the little
// finger at 3.28 s (measured, session 11).
TEST_F(PhysicsCli, SwapBenchRunsTheSeedsFromTheFirstSeed) {
  const std::string tape =
      std::string(skillsynth::test::sourceDir()) + "/config/tapes/swap_placed_a.csv";
  const auto play = [&](const std::string& extra) {
    const CommandResult r =
        run("swap-bench " + tape + " --speedup 2.5 --only ball_large_metal --seeds 1 --seconds 4 " +
            extra + " --json");
    EXPECT_EQ(r.status, 0) << r.err;
    return nlohmann::json::parse(r.out);
  };
  const auto first = play("");
  const auto tenth = play("--first-seed 10");
  EXPECT_EQ(first.at("first_seed").get<int>(), 1);
  EXPECT_EQ(tenth.at("first_seed").get<int>(), 10);
  const auto& r1 = first.at("conditions").at(0).at("per_run").at(0);
  const auto& r10 = tenth.at("conditions").at(0).at("per_run").at(0);
  EXPECT_EQ(r1.at("seed").get<int>(), 1);
  EXPECT_FALSE(r1.at("dropped").get<bool>());
  EXPECT_EQ(r1.at("swaps").get<int>(), 1);
  EXPECT_EQ(r10.at("seed").get<int>(), 10);
  EXPECT_TRUE(r10.at("dropped").get<bool>());
  EXPECT_NEAR(r10.at("drop_t_s").get<double>(), 3.28, 0.05);
  EXPECT_EQ(r10.at("drop_side"), "little");
  EXPECT_EQ(run("swap-bench " + tape + " --nominal --first-seed 0").status, 2);
}

TEST_F(PhysicsCli, SwapBenchPlotsSwapsPerMinuteAgainstTheSpeedup) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "gnuplot not installed";
  }
  const std::string tape =
      std::string(skillsynth::test::sourceDir()) + "/config/tapes/" + SKILLSYNTH_SWAP_TAPE;
  const CommandResult r = run("swap-bench " + tape + " --speedup 2 --nominal --seconds 1 --plot " +
                              path("speedup.png") + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).at("plot"), path("speedup.png"));
  std::ifstream png(path("speedup.png"), std::ios::binary);
  char magic[4] = {};
  png.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  // A step that does not divide the 2 ms period is bad input.
  EXPECT_EQ(run("swap-bench " + tape + " --nominal --seconds 1 --timestep 0.0003").status, 2);
}

}  // namespace
