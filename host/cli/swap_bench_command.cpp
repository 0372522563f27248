// `skillsynth swap-bench TAPE [--speedup A] [--seconds S] [--suite N|--nominal]
// [--trace FILE.csv] [--json]`: the study's experiments on the physics bench
// (host/physics/swap_suite.hpp). Without --speedup: the raw tape looped,
// smoothed without kicks, smoothed with kicks and the speed-up sweep, each
// over the suite; with --speedup A only condition 3 (smoothing + kicks) at A
// (--ablate-kicks adds the same without kicks: what the kicks are worth at A);
// --improved plays condition 3 prepared as swap-improve wrote into the tape
// (without kicks, speedup_A_no_kicks, when its line says "kicks off").

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "command_registry.hpp"
#include "input_refusal.hpp"
#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/physics/ball_placement.hpp"
#include "skillsynth/host/physics/swap_plot.hpp"
#include "skillsynth/host/physics/swap_suite.hpp"
#include "skillsynth/host/recording.hpp"
#include "skillsynth/host/traj/prepare_recording.hpp"
#include "swap_bench_plan.hpp"
#include "swap_bench_report.hpp"

namespace skillsynth::cli {
namespace {

namespace physics = host::physics;
namespace traj = host::traj;

// A condition's one-line summary on standard error, the figures a long
// study is watched by.
void printConditionLine(const std::string& name, const physics::ConditionScore& score) {
  std::fprintf(stderr,
               "swap-bench: %-16s swaps %4d  drops %3d  clean (no drop, >= %d swaps) %3d/%zu runs, "
               "%2d/%d perturbations  %.1f swaps/min  tracking rms %.2f mrad  (%.0f s simulated in "
               "%.1f s wall, %.1f s CPU: %.1fx real time on the CPU)\n",
               name.c_str(), score.swaps, score.drops, score.required_swaps, score.clean_runs,
               score.runs.size(), score.clean_perturbations, score.perturbations,
               score.swaps_per_minute, score.tracking_rms_rad * 1e3, score.simulated_s,
               score.wall_s, score.cpu_s, score.cpu_s > 0 ? score.simulated_s / score.cpu_s : 0.0);
}

// --plot: the sweep's swaps per minute against alpha; an exit code.
int plotSweep(const SwapBenchOptions& o, const nlohmann::json& per_condition) {
  try {
    physics::plotSpeedup(speedupPoints(per_condition, o.alphas),
                         "swap-bench " + o.tape + ": swaps per minute against alpha", o.plot);
  } catch (const std::invalid_argument& e) {
    std::cerr << "swap-bench: --plot: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::runtime_error& e) {
    std::cerr << "swap-bench: --plot: " << e.what() << "\n";
    return kExitFailed;
  }
  return kExitOk;
}

int run(const SwapBenchOptions& o) {
  physics::BenchModel model;
  host::Recording tape;
  SwapBenchPlan plan;
  const int read = readOrRefuse("swap-bench", [&] {
    model = physics::loadBenchModel(o.robot, o.timestep_s);
    tape = host::readRecording(o.tape);
    (void)physics::actuatorTape(tape, model.robot, o.tape);  // every column an actuator
    plan = planSwapBench(o, tape);
  });
  if (read != kExitOk) {
    return read;
  }
  physics::RunOptions run_options;
  run_options.seconds = o.seconds;
  run_options.lead_in = plan.lead_in;
  try {
    run_options.start = physics::parseStartProtocol(o.start_protocol);
  } catch (const std::invalid_argument& e) {
    std::cerr << "swap-bench: --start-protocol: " << e.what() << "\n";
    return kExitBadInput;
  }
  nlohmann::json out = benchHeadJson(o, plan, run_options.start);
  nlohmann::json per_condition = nlohmann::json::array();
  BenchTotals totals;
  bool trace_written = false;
  for (const physics::TapeCondition& c : plan.conditions) {
    physics::ConditionScore score;
    double tape_period_s = 0.0;
    nlohmann::json kicks;
    try {
      // The kicks prepare finds at this threshold (kept, or taken out with
      // --no-kicks): what the kick ablation ablates.
      kicks = kicksFoundJson(
          traj::prepareRecording(tape, o.tape, c.prepare, false).trajectory.kicks, tape);
      const physics::ActuatorTape prepared = physics::prepareForBench(tape, o.tape, c, model.robot);
      tape_period_s = prepared.periodS();
      score = physics::scoreCondition(model, prepared, c.name, plan.suite, plan.seeds, run_options,
                                      !o.trace.empty() && !trace_written, o.first_seed);
    } catch (const host::InputError& e) {
      std::cerr << "swap-bench: " << e.what() << "\n";
      return kExitBadInput;
    } catch (const std::invalid_argument& e) {
      std::cerr << "swap-bench: " << c.name << ": " << e.what() << "\n";
      return kExitBadInput;
    }
    if (!o.trace.empty() && !trace_written && !score.runs.empty()) {
      base::writeFileAtomically(o.trace, traceCsv(score.runs.front().run.trace));
      trace_written = true;
    }
    printConditionLine(c.name, score);
    totals.add(score);
    per_condition.push_back(conditionJson(score, tape_period_s, o.seconds));
    per_condition.back()["kicks_found"] = kicks;
    per_condition.back()["kicks_kept"] = c.prepare.kicks ? kicks.size() : 0;
  }
  totals.writeTo(out);
  out["conditions"] = per_condition;
  out["timestep_s"] = model.physics.timestep_s;
  if (!o.plot.empty()) {
    if (const int rc = plotSweep(o, per_condition); rc != kExitOk) {
      return rc;
    }
    out["plot"] = o.plot;
  }
  if (o.json) {
    std::cout << out.dump(2) << "\n";
  }
  return kExitOk;
}

const CommandRegistration kRegistration{
    "swap-bench",
    "run a ball-swap tape on the physics bench (MuJoCo hand, the RT controller at simulated time)",
    [](CLI::App& sub) {
      auto o = std::make_shared<SwapBenchOptions>();
      sub.add_option("tape", o->tape, "recording CSV of the swap (a 30 Hz operator-like tape)")
          ->required();
      sub.add_option("--robot", o->robot, "robot description with physics:")->capture_default_str();
      sub.add_option("--speedup", o->speedup,
                     "run only condition 3 (smoothing + kicks) at this speed-up alpha")
          ->check(CLI::Range(0.05, 20.0));
      sub.add_flag("--improved", o->improved,
                   "run only condition 3 prepared as the tape's '# swap-improve:' line says "
                   "(its speed-up unless --speedup, its smoothing and loop blend; without kicks "
                   "after 'kicks off'): the skill swap-improve judged");
      sub.add_flag("--ablate-kicks", o->ablate_kicks,
                   "with --speedup or --improved: also run the same preparation without kicks "
                   "(speedup_A_no_kicks; with them for a 'kicks off' tape), the kick ablation "
                   "at that speed");
      sub.add_option("--kick-threshold-deg", o->kick_threshold_deg,
                     "prepare's kick threshold per 30 Hz cycle in the smoothed conditions (the "
                     "study's 4.5; lower for a tape with smaller kicks)")
          ->capture_default_str()
          ->check(CLI::Range(0.01, 90.0));
      // The ranges are swap-improve's search box.
      sub.add_option("--sigma2", o->sigma2_s2,
                     "prepare's smoothing sigma^2 in every smoothed condition, s^2 (the study's "
                     "0.1; a swap-improve tape's own from its comment)")
          ->check(CLI::Range(0.02, 0.5));
      sub.add_option("--kernels-per-s", o->kernels_per_s,
                     "prepare's smoothing kernels per second of the tape (the study's 8)")
          ->check(CLI::Range(4.0, 16.0));
      sub.add_option("--loop-blend", o->loop_blend_s,
                     "prepare's loop blend, s of the played tape (0.3 by default)")
          ->check(CLI::Range(0.0, 0.5));
      sub.add_option("--seconds", o->seconds, "simulated seconds per run")
          ->capture_default_str()
          ->check(CLI::Range(0.5, 3600.0));
      auto* suite = sub.add_option("--suite", o->suite, "perturbations of the randomisation suite")
                        ->capture_default_str()
                        ->check(CLI::Range(1, physics::kMaxSuite));
      sub.add_option("--only", o->only,
                     "run only these perturbations of the suite (names as in the JSON; the "
                     "nominal reference run is still played)")
          ->delimiter(',');
      auto* held_out =
          sub.add_flag("--held-out", o->held_out,
                       "play swap-improve's held-out suite (the same kinds at other magnitudes and "
                       "directions) instead of the training one");
      sub.add_flag("--nominal", o->nominal, "only the unperturbed condition (one seed)")
          ->excludes(suite)
          ->excludes(held_out);
      sub.add_option("--seeds", o->seeds, "seeds per perturbation")
          ->capture_default_str()
          ->check(CLI::Range(1, 100));
      sub.add_option("--first-seed", o->first_seed,
                     "the first seed of each perturbation (seeds FIRST..FIRST+SEEDS-1: seeds a "
                     "tape was not chosen on, held out; the nominal reference stays seed 1)")
          ->capture_default_str()
          ->check(CLI::Range(1, 10000));
      sub.add_option("--alphas", o->alphas, "speed-ups of the sweep")->delimiter(',');
      sub.add_option("--trace", o->trace,
                     "write the first run's ball centres (palm frame, 100 Hz) as CSV "
                     "t,a_x,a_y,a_z,b_x,b_y,b_z in m");
      sub.add_option("--plot", o->plot,
                     "draw swaps per minute (and clean runs) against the speed-up to this PNG "
                     "(gnuplot)");
      sub.add_option("--timestep", o->timestep_s,
                     "MuJoCo step, s, instead of the description's (must divide the 2 ms "
                     "period: the step check)")
          ->check(CLI::Range(1e-5, 0.002));
      sub.add_option("--start-protocol", o->start_protocol,
                     "how a run starts: placed (the study's: the hand in the tape's first "
                     "posture, the balls set down in it clear of the fingers, held by damping "
                     "for 1 s, then 0.5 s on their own; moved across the palm 2 mm at a time "
                     "until the posture holds both) or rest (until session 8: the hand from "
                     "its rest posture, blended to the tape's first sample while the balls "
                     "settle)")
          ->capture_default_str()
          ->check(CLI::IsMember({"rest", "placed"}));
      sub.add_option("--lead-in-s", o->lead_in_s,
                     "a soft start for every run: the tape's playback rate ramps linearly from "
                     "--lead-in-from to 1 over its first this many s (0: none; --improved: the "
                     "tape line's lead-in unless given)")
          ->check(CLI::Range(0.0, 600.0));
      sub.add_option("--lead-in-from", o->lead_in_from,
                     "the lead-in's playback rate at the start, in (0, 1] (default 1: none)")
          ->check(CLI::Range(0.0, 1.0));
      sub.add_flag("--json", o->json, "print the results as one JSON object");
      return [o]() { return run(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
