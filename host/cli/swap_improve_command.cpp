// `skillsynth swap-improve TAPE -o improved.csv`: the robot improves its own
// skill (issue 16): CMA-ES over the prepared tape's free parameters (speed-up,
// kick amplitudes and instants, smoothing) for swaps per minute with no drop
// over the randomisation suite, then judged on a second suite it never saw
// (host/physics/swap_improve.hpp); with --free-keyframes the gait itself,
// with --stages the speed-up raised stage by stage.

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "input_refusal.hpp"
#include "skillsynth/host/physics/keyframe_tape.hpp"
#include "skillsynth/host/physics/playback_lead_in.hpp"
#include "skillsynth/host/physics/swap_improve.hpp"
#include "skillsynth/host/recording.hpp"
#include "swap_improve_plan.hpp"
#include "swap_improve_report.hpp"

namespace skillsynth::cli {
namespace {

namespace physics = host::physics;

// The search's progress on standard error, a line a generation.
void printProgress(const physics::SuiteSearchProgress& p) {
  const physics::ImproveParams m = physics::decodeImprove(p.mean);
  if (p.generation == 0) {
    std::fprintf(stderr, "swap-improve: start alpha %.2f", m.alpha);
  } else {
    std::fprintf(stderr,
                 "swap-improve: generation %d, %ld/%ld evaluations, f best %.2f mean %.2f, "
                 "mean alpha %.2f",
                 p.generation, p.evaluations, p.budget, p.generation_best_f, p.generation_mean_f,
                 m.alpha);
  }
  if (p.validated) {
    std::fprintf(stderr, "; validated %d/%d clean, %.1f swaps/min", p.validation.clean_runs,
                 p.validation.runs, p.validation.swaps_per_minute);
  }
  if (p.draw_validated) {
    std::fprintf(stderr, "; best draw (f %.2f, alpha %.2f) validated %d/%d clean, %.1f swaps/min",
                 p.draw_f, physics::decodeImprove(p.draw).alpha, p.draw_validation.clean_runs,
                 p.draw_validation.runs, p.draw_validation.swaps_per_minute);
  }
  std::fprintf(stderr, "; best %d/%d clean, %.1f swaps/min; %.0f s wall, %.0f s simulated\n",
               p.best.clean_runs, p.best.runs, p.best.swaps_per_minute, p.wall_s, p.simulated_s);
}

// The last line: the tape written and its judgement beside the start's.
void printSummary(const SwapImproveCliOptions& o, const physics::SwapImproveResult& r) {
  std::fprintf(stderr,
               "swap-improve: wrote %s: alpha %.2f (tape period %.2f s); held-out suite %d/%d runs "
               "clean, %.1f swaps/min (%.2f s per swap; the start: %d/%d clean, %.1f swaps/min); "
               "%ld evaluations, %.0f s search + %.0f s held-out\n",
               o.output.c_str(), r.best.alpha, o.period_s / r.best.alpha, r.holdout.clean_runs,
               r.holdout.runs, r.holdout.swaps_per_minute,
               r.holdout.swaps_per_minute > 0 ? 60.0 / r.holdout.swaps_per_minute : 0.0,
               r.start.clean_runs, r.start.runs, r.start.swaps_per_minute, r.search.evaluations,
               r.search.wall_s, r.holdout_wall_s);
}

int run(const SwapImproveCliOptions& o) {
  physics::BenchModel model;
  Eigen::VectorXd keyframes;
  physics::SwapImproveOptions options;
  const int read = readOrRefuse("swap-improve", [&] {
    model = physics::loadBenchModel(o.robot);
    keyframes = physics::keyframeParams(host::readRecording(o.tape), o.tape);
    options = planSwapImprove(o, keyframes, model.robot);
  });
  if (read != kExitOk) {
    return read;
  }
  const physics::SwapImproveResult r = physics::improveSkill(
      model, keyframes, options, printProgress,
      [&](const physics::CurriculumStage& s, const Eigen::VectorXd& best) {
        const physics::ImproveParams b = physics::decodeImprove(best);
        std::fprintf(stderr,
                     "swap-improve: stage alpha %.2f (tape period %.2f s): %s, %d/%d clean, "
                     "%.1f swaps/min; kept so far: alpha %.3f, sigma2 %.4f s^2, %.3f kernels/s, "
                     "loop blend %.4f s\n",
                     s.alpha, o.period_s / s.alpha, s.kept ? "kept" : "not kept", s.clean_runs,
                     s.runs, s.swaps_per_minute, b.alpha, b.sigma2_s2, b.kernels_per_s,
                     b.loop_blend_s);
        // Saved after every stage, so a curriculum cut short keeps what it reached.
        if (s.kept && !o.keyframes_out.empty()) {
          host::writeRecording(o.keyframes_out,
                               physics::improvedKeyframeTape(keyframes, best, o.period_s,
                                                             model.robot, !o.no_kicks, o.lead_in));
        }
      });
  host::writeRecording(o.output, r.prepared);
  if (!o.keyframes_out.empty()) {
    host::writeRecording(o.keyframes_out, r.keyframe_tape);
  }
  if (o.json) {
    std::cout << improveReportJson(o, options.search.weights, r).dump(2) << "\n";
  }
  printSummary(o, r);
  return holdoutClean(r) ? kExitOk : kExitFailed;
}

const CommandRegistration kRegistration{
    "swap-improve",
    "improve a swap tape on the physics bench: CMA-ES over speed-up, kicks and smoothing for "
    "swaps/min without drops, judged on a held-out suite",
    [](CLI::App& sub) {
      auto o = std::make_shared<SwapImproveCliOptions>();
      sub.add_option("tape", o->tape, "a swap-search tape (its keyframe parameters are kept)")
          ->required();
      sub.add_option("-o,--output", o->output, "the improved tape as played (prepared CSV)")
          ->required();
      sub.add_option("--robot", o->robot, "robot description with physics:")->capture_default_str();
      sub.add_option("--seed", o->seed, "CMA-ES seed")->capture_default_str();
      sub.add_option("--budget", o->budget, "candidates evaluated (whole generations)")
          ->capture_default_str()
          ->check(CLI::Range(0L, 1000000L));
      sub.add_option("--alpha", o->start_alpha, "speed-up to start from")
          ->capture_default_str()
          ->check(CLI::Range(1.0, 20.0));
      sub.add_option("--max-alpha", o->max_alpha, "largest speed-up searched")
          ->capture_default_str()
          ->check(CLI::Range(1.0, 20.0));
      sub.add_option("--period", o->period_s, "the tape's period before the speed-up, s")
          ->capture_default_str()
          ->check(CLI::Range(1.0, 60.0));
      sub.add_option("--suite", o->suite,
                     "perturbations trained on (the held-out suite has as many, other values)")
          ->capture_default_str()
          ->check(CLI::Range(1, physics::kMaxSuite));
      sub.add_option("--per-eval", o->per_eval, "runs per candidate, the nominal one included")
          ->capture_default_str()
          ->check(CLI::Range(1, physics::kMaxSuite + 1));
      sub.add_option("--validate-every", o->validate_every,
                     "generations between playing the mean on the whole training suite")
          ->capture_default_str()
          ->check(CLI::Range(1, 1000));
      sub.add_option("--seconds", o->seconds, "simulated seconds per run while searching")
          ->capture_default_str()
          ->check(CLI::Range(1.0, 600.0));
      sub.add_option("--validate-seconds", o->validate_seconds, "per validation run")
          ->capture_default_str()
          ->check(CLI::Range(1.0, 600.0));
      sub.add_option("--validate-seeds", o->validate_seeds, "seeds per condition in a validation")
          ->capture_default_str()
          ->check(CLI::Range(1, 100));
      sub.add_option("--holdout-seeds", o->holdout_seeds, "seeds per held-out perturbation")
          ->capture_default_str()
          ->check(CLI::Range(1, 100));
      sub.add_option("--holdout-seconds", o->holdout_seconds, "per held-out run")
          ->capture_default_str()
          ->check(CLI::Range(1.0, 3600.0));
      sub.add_option("--sigma", o->sigma0, "CMA-ES initial step")
          ->capture_default_str()
          ->check(CLI::Range(1e-4, 1.0));
      sub.add_option("--population", o->population, "CMA-ES population (0: its default)")
          ->capture_default_str()
          ->check(CLI::Range(0, 1000));
      sub.add_option("--start-protocol", o->start_protocol,
                     "how every run starts, as swap-bench's (rest or placed)")
          ->capture_default_str();
      sub.add_option("--loop-blend", o->loop_blend_s,
                     "the start's loop blend, s of the played tape (prepare's; searched)")
          ->capture_default_str()
          ->check(CLI::Range(0.0, 0.5));
      sub.add_option("--sigma2", o->sigma2_s2, "the start's smoothing sigma^2, s^2 (searched)")
          ->capture_default_str()
          ->check(CLI::Range(0.02, 0.5));
      sub.add_option("--kernels-per-s", o->kernels_per_s,
                     "the start's smoothing kernels per second (searched)")
          ->capture_default_str()
          ->check(CLI::Range(4.0, 16.0));
      sub.add_flag("--free-keyframes", o->free_keyframes,
                   "search the keyframes' timing and angles too (51 more parameters)");
      sub.add_option("--stages", o->stages,
                     "speed curriculum: speed-ups trained one after the other, each the floor of "
                     "its stage, from the last kept stage (comma-separated, above --alpha)")
          ->delimiter(',');
      sub.add_option("--stage-budget", o->stage_budget,
                     "candidates per stage (0: --budget over the planned stages)")
          ->capture_default_str()
          ->check(CLI::Range(0L, 1000000L));
      sub.add_option("--stage-slack", o->stage_slack,
                     "a stage is kept with the start's validated clean runs less this")
          ->capture_default_str()
          ->check(CLI::Range(0, 1000));
      sub.add_option("--stage-retries", o->stage_retries,
                     "failed stages retried halfway (in log alpha) before the curriculum ends")
          ->capture_default_str()
          ->check(CLI::Range(0, 100));
      sub.add_option("--keyframes-out", o->keyframes_out,
                     "also write the improved keyframe tape before prepare (its parameters in it; "
                     "after every kept stage too)");
      sub.add_flag("--validate-best-draw", o->validate_best_draw,
                   "at each validation also play the best draw since the last one (lowest f); "
                   "either validated point can be a stage's result");
      sub.add_flag("--no-kicks", o->no_kicks,
                   "prepare every candidate without kicks (swap-bench --ablate-kicks' "
                   "speedup_A_no_kicks): the tape's own kicks stay in its keyframes, smoothed "
                   "with them, and are not searched; the tapes written say 'kicks off'");
      sub.add_option("--weight", o->weights,
                     "NAME=W (repeatable): a run of that training condition (nominal or a "
                     "perturbation of --suite) weighs W in a candidate's mean (default 1); the "
                     "validations, the stages' and the held-out judgement count every run alike");
      sub.add_option("--lead-in-s", o->lead_in.seconds,
                     "a soft start for every run (every candidate, validation and the held-out "
                     "judgement): the tape's playback rate ramps linearly to 1 over its first "
                     "this many s (0: none); written into the tapes' line")
          ->capture_default_str()
          ->check(CLI::Range(0.0, 600.0));
      sub.add_option("--lead-in-from", o->lead_in.from_rate,
                     "the lead-in's playback rate at the start, in (0, 1]")
          ->capture_default_str()
          ->check(CLI::Range(0.0, 1.0));
      sub.add_flag("--json", o->json, "print the result as one JSON object");
      return [o]() { return run(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
