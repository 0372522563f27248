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

#include "command_registry.hpp"
#include "skillsynth/hal/config_error.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/physics/keyframe_tape.hpp"
#include "skillsynth/host/physics/swap_search.hpp"
#include "skillsynth/host/recording.hpp"

namespace skillsynth::cli {
namespace {

namespace physics = host::physics;

struct SwapSearchCliOptions {
  std::string output;
  std::string robot = "config/gifu_hand.yaml";
  std::uint64_t seed = 1;
  long budget = 600;
  double period_s = 7.5;
  double periods = 2.0;
  int suite = 0;  // 0: nominal only
  std::string from;
  double sigma0 = 0.15;
  bool json = false;
};

int run(const SwapSearchCliOptions& o) {
  physics::BenchModel model;
  physics::SwapSearchOptions options;
  try {
    model = physics::loadBenchModel(o.robot);
    if (!o.from.empty()) {
      options.x0 = physics::keyframeParams(host::readRecording(o.from), o.from);
    }
    if (o.suite > 0) {
      options.suite = physics::perturbationSuite(o.suite);
      options.suite.insert(options.suite.begin(), physics::nominalSuite().front());
    }
  } catch (const hal::ConfigError& e) {
    std::cerr << "swap-search: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const host::InputError& e) {
    std::cerr << "swap-search: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "swap-search: " << e.what() << "\n";
    return kExitBadInput;
  }
  options.seed = o.seed;
  options.budget = o.budget;
  options.period_s = o.period_s;
  options.periods = o.periods;
  options.sigma0 = o.sigma0;
  const physics::SwapSearchResult r =
      physics::searchSwapTape(model, options, [](const physics::SwapSearchProgress& p) {
        std::fprintf(stderr,
                     "swap-search: generation %d, %ld evaluations, best f %.3f (%d swaps%s), "
                     "sigma %.3g\n",
                     p.cma.iteration, p.cma.evaluations, p.cma.best_f, p.best_swaps,
                     p.best_dropped ? ", drops" : ", no drop", p.cma.sigma);
      });
  host::writeRecording(o.output, r.tape);
  const bool found = r.best_swaps > 0 && !r.best_dropped;
  if (o.json) {
    std::cout << nlohmann::json{{"output", o.output},
                                {"seed", o.seed},
                                {"budget", o.budget},
                                {"evaluations", r.evaluations},
                                {"best_f", r.best_f},
                                {"swaps", r.best_swaps},
                                {"dropped", r.best_dropped},
                                {"evaluated_s", o.period_s * o.periods},
                                {"found", found},
                                {"stop", r.stop_reason},
                                {"wall_s", r.wall_s},
                                {"simulated_s", r.simulated_s}}
                     .dump(2)
              << "\n";
  }
  std::fprintf(stderr,
               "swap-search: wrote %s: %d swaps in %.1f s %s, %ld evaluations, %.0f s "
               "(%.0f s simulated)\n",
               o.output.c_str(), r.best_swaps, o.period_s * o.periods,
               r.best_dropped ? "with a drop" : "without a drop", r.evaluations, r.wall_s,
               r.simulated_s);
  return found ? kExitOk : kExitFailed;
}

const CommandRegistration kRegistration{
    "swap-search",
    "search a keyframe swap tape with kicks on the physics bench (CMA-ES), write it as a 30 Hz "
    "recording",
    [](CLI::App& sub) {
      auto o = std::make_shared<SwapSearchCliOptions>();
      sub.add_option("-o,--output", o->output, "recording CSV to write (the best tape found)")
          ->required();
      sub.add_option("--robot", o->robot, "robot description with physics:")->capture_default_str();
      sub.add_option("--seed", o->seed, "CMA-ES seed")->capture_default_str();
      sub.add_option("--budget", o->budget, "evaluations (each plays the tape on the bench)")
          ->capture_default_str()
          ->check(CLI::Range(2L, 1000000L));
      sub.add_option("--period", o->period_s, "tape period, s (one swap at the study's pace)")
          ->capture_default_str()
          ->check(CLI::Range(1.0, 60.0));
      sub.add_option("--periods", o->periods, "periods played per evaluation")
          ->capture_default_str()
          ->check(CLI::Range(1.0, 20.0));
      sub.add_option("--suite", o->suite,
                     "also judge each candidate on the first N perturbations (worst counts)")
          ->capture_default_str()
          ->check(CLI::Range(0, physics::kMaxSuite));
      sub.add_option("--from", o->from,
                     "start from the parameters of an earlier swap-search tape (its comments)");
      sub.add_option("--sigma", o->sigma0, "CMA-ES initial step, rad")
          ->capture_default_str()
          ->check(CLI::Range(1e-4, 1.0));
      sub.add_flag("--json", o->json, "print the result as one JSON object");
      return [o]() { return run(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
