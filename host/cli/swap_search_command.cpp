// `skillsynth swap-search -o tape.csv [--seed S] [--budget EVALS]`: a
// starting tape for the ball swap, found on the physics bench by CMA-ES over
// a keyframe trajectory with kicks (host/physics/swap_search.hpp), written as
// a 30 Hz recording CSV like an operator's tape.

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "input_refusal.hpp"
#include "skillsynth/host/physics/swap_search.hpp"
#include "skillsynth/host/recording.hpp"
#include "swap_search_plan.hpp"
#include "swap_search_report.hpp"

namespace skillsynth::cli {
namespace {

namespace physics = host::physics;

// The search's progress on standard error, a line a generation.
void printProgress(const physics::SwapSearchProgress& p) {
  if (p.generation == 0) {
    std::fprintf(stderr, "swap-search: start");
  } else {
    std::string conditions;
    for (const std::string& c : p.conditions) {
      conditions += (conditions.empty() ? "" : ",") + c;
    }
    std::fprintf(stderr,
                 "swap-search: generation %d, %ld/%ld evaluations, f best %.2f mean %.2f, "
                 "sigma %.3g on %s",
                 p.generation, p.evaluations, p.budget, p.generation_best_f, p.generation_mean_f,
                 p.sigma, conditions.c_str());
  }
  if (p.validated) {
    std::fprintf(stderr, "; validated: %d/%d clean, %d swaps", p.validation.clean_runs,
                 p.validation.runs, p.validation.swaps);
  }
  if (p.draw_validated) {
    std::fprintf(stderr, "; best draw (f %.2f) validated: %d/%d clean, %d swaps", p.draw_f,
                 p.draw_validation.clean_runs, p.draw_validation.runs, p.draw_validation.swaps);
  }
  std::fprintf(stderr,
               "; best %d/%d clean, %d swaps (fewest %d); %.0f s wall, %.0f s "
               "simulated\n",
               p.best.clean_runs, p.best.runs, p.best.swaps, p.best.min_swaps, p.wall_s,
               p.simulated_s);
}

// The last line: the tape written and its validation.
void printSummary(const SwapSearchCliOptions& o, const physics::SwapSearchResult& r) {
  std::fprintf(stderr,
               "swap-search: wrote %s: %d/%d runs clean over %.1f s (nominal + suite %d), %d "
               "swaps in them (fewest %d), %ld evaluations, %.0f s (%.0f s simulated)\n",
               o.output.c_str(), r.best.clean_runs, r.best.runs,
               playedPeriodS(o) * o.validate_periods, o.suite, r.best.swaps, r.best.min_swaps,
               r.evaluations, r.wall_s, r.simulated_s);
}

int run(const SwapSearchCliOptions& o) {
  physics::BenchModel model;
  physics::SwapSearchOptions options;
  const int read = readOrRefuse("swap-search", [&] {
    model = physics::loadBenchModel(o.robot);
    options = planSwapSearch(o);
  });
  if (read != kExitOk) {
    return read;
  }
  if (o.checkpoint) {
    options.checkpoint = [&o](const host::Recording& tape, const physics::SwapSearchProgress& p) {
      host::Recording marked = tape;
      marked.comments.push_back(checkpointComment(p));
      host::writeRecording(o.output, marked);
    };
  }
  const physics::SwapSearchResult r = physics::searchSwapTape(model, options, printProgress);
  host::writeRecording(o.output, r.tape);
  if (o.json) {
    std::cout << searchReportJson(o, options, r).dump(2) << "\n";
  }
  printSummary(o, r);
  return searchFound(r) ? kExitOk : kExitFailed;
}

const CommandRegistration kRegistration{
    "swap-search",
    "search a keyframe swap tape with kicks on the physics bench (CMA-ES), write it as a 30 Hz "
    "recording; exit 1 when no validated run of it is clean (the best tape is written all the "
    "same, so a search that ran out of budget leaves its result)",
    [](CLI::App& sub) {
      auto o = std::make_shared<SwapSearchCliOptions>();
      sub.add_option("-o,--output", o->output, "recording CSV to write (the best tape found)")
          ->required();
      sub.add_option("--robot", o->robot, "robot description with physics:")->capture_default_str();
      sub.add_option("--seed", o->seed, "CMA-ES seed")->capture_default_str();
      sub.add_option("--budget", o->budget,
                     "candidates evaluated, whole generations (each plays --per-eval runs); "
                     "below the population only the start is played on the suite")
          ->capture_default_str()
          ->check(CLI::Range(0L, 1000000L));
      sub.add_option("--period", o->period_s, "tape period, s (one swap at the study's pace)")
          ->capture_default_str()
          ->check(CLI::Range(1.0, 60.0));
      sub.add_option("--periods", o->periods, "periods played per run while searching")
          ->capture_default_str()
          ->check(CLI::Range(0.1, 20.0));
      sub.add_option("--suite", o->suite,
                     "judge candidates on the first N perturbations (0: the nominal condition "
                     "only)")
          ->capture_default_str()
          ->check(CLI::Range(0, physics::kMaxSuite));
      sub.add_option("--per-eval", o->per_eval,
                     "conditions per evaluation: the nominal one and the next of the suite in "
                     "turn, each with a new seed (the mean counts)")
          ->capture_default_str()
          ->check(CLI::Range(1, physics::kMaxSuite + 1));
      sub.add_option("--validate-every", o->validate_every,
                     "generations between playing the CMA-ES mean on the whole suite")
          ->capture_default_str()
          ->check(CLI::Range(1, 1000));
      sub.add_option("--validate-periods", o->validate_periods, "periods a validation run plays")
          ->capture_default_str()
          ->check(CLI::Range(0.1, 100.0));
      sub.add_option("--validate-seeds", o->validate_seeds, "seeds per condition in a validation")
          ->capture_default_str()
          ->check(CLI::Range(1, 100));
      sub.add_option("--population", o->population, "CMA-ES population (0: its default)")
          ->capture_default_str()
          ->check(CLI::Range(0, 1000));
      sub.add_option("--from", o->from,
                     "start from the parameters of an earlier swap-search tape (its comments)");
      sub.add_option("--family", o->family,
                     "what is searched: the 59 keyframe parameters, or the 10 of the wave gait "
                     "(wave_gait.hpp)")
          ->capture_default_str()
          ->check(CLI::IsMember({"keyframes", "wave"}));
      sub.add_option("--start", o->start,
                     "the keyframe search's start without --from: the hand-made tray gait, or "
                     "the wave gait's start (wave_gait.hpp)")
          ->capture_default_str()
          ->check(CLI::IsMember({"tray", "wave"}));
      sub.add_option("--sigma", o->sigma0, "CMA-ES initial step, rad")
          ->capture_default_str()
          ->check(CLI::Range(1e-4, 1.0));
      sub.add_option("--speedup", o->speedup,
                     "judge each candidate as swap-bench --speedup A plays it (smoothing + "
                     "kicks, sped up by A) instead of the raw tape looped; periods are then "
                     "the sped-up tape's")
          ->check(CLI::Range(0.0, 20.0));
      sub.add_option("--weight", o->weights,
                     "NAME=W: a run of that condition (nominal or a perturbation) weighs W in "
                     "a candidate's mean (default 1); validations count every run alike");
      sub.add_flag("--checkpoint", o->checkpoint,
                   "write the best validated tape to --output after every validation that "
                   "beats the earlier ones (the start's first), marked as a checkpoint, so a "
                   "search stopped early leaves its result; the end writes it unmarked");
      sub.add_flag("--validate-best-draw", o->validate_best_draw,
                   "at each validation also play the best draw since the last one (lowest f) "
                   "on the whole suite; either validated point can be the result");
      sub.add_flag("--json", o->json, "print the result as one JSON object");
      return [o]() { return run(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
