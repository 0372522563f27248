// `skillsynth swap-bench TAPE [--speedup A] [--seconds S] [--suite N|--nominal]
// [--trace FILE.csv] [--json]`: the study's experiments on the physics bench
// (host/physics/swap_suite.hpp). Without --speedup: the raw tape looped,
// smoothed without kicks, smoothed with kicks and the speed-up sweep, each
// over the suite; with --speedup A only condition 3 (smoothing + kicks) at A
// (--ablate-kicks adds the same without kicks: what the kicks are worth at A);
// --improved plays condition 3 prepared as swap-improve wrote into the tape
// (without kicks, speedup_A_no_kicks, when its line says "kicks off").

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/hal/config_error.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/physics/ball_placement.hpp"
#include "skillsynth/host/physics/improved_preparation.hpp"
#include "skillsynth/host/physics/playback_lead_in.hpp"
#include "skillsynth/host/physics/swap_plot.hpp"
#include "skillsynth/host/physics/swap_streak.hpp"
#include "skillsynth/host/physics/swap_suite.hpp"
#include "skillsynth/host/recording.hpp"
#include "skillsynth/host/traj/prepare_recording.hpp"

namespace skillsynth::cli {
namespace {

namespace physics = host::physics;
namespace traj = host::traj;

struct SwapBenchOptions {
  std::string tape;
  std::string robot = "config/gifu_hand.yaml";
  double speedup = 0.0;  // 0: the whole study (or --improved's)
  bool improved = false;
  bool ablate_kicks = false;
  /// prepare's kick threshold for every smoothed condition; the study's
  /// 4.5 deg by default. A tape whose kicks are smaller (a searched one) needs
  /// a lower one, or prepare finds no kick to keep or to take out.
  double kick_threshold_deg = 4.5;
  /// prepare's smoothing and loop blend for every condition (the study's
  /// defaults when absent): a tape swap-improve prepared with other ones
  /// plays here as it did there (its swap-improve comment gives them).
  std::optional<double> sigma2_s2;
  std::optional<double> kernels_per_s;
  std::optional<double> loop_blend_s;
  double seconds = 60.0;
  int suite = 14;
  /// swap-improve's held-out suite (variant 1) instead of the training one,
  /// so its judgement's runs can be read one by one.
  bool held_out = false;
  bool nominal = false;
  int seeds = 5;
  int first_seed = 1;
  std::vector<double> alphas{1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0};
  std::vector<std::string> only;  // perturbations of the suite to run; empty: all
  std::string trace;
  std::string plot;
  double timestep_s = 0.0;  // 0: the description's
  std::string start_protocol = physics::toString(physics::RunOptions{}.start);
  /// The playback's soft start for every run (playback_lead_in.hpp); absent:
  /// --improved's tape line's, else none.
  std::optional<double> lead_in_s;
  std::optional<double> lead_in_from;
  bool json = false;
};

// Target B: the window the study's "20 consecutive swaps in 60 s" is about.
constexpr double kTargetWindowS = 60.0;
// A swap later than this many tape periods after the one before breaks a
// streak (the tapes swap once per period: one period missed).
constexpr double kStreakGapPeriods = 1.5;

std::string traceCsv(const std::vector<physics::BallSample>& trace) {
  std::ostringstream out;
  out << "t,a_x,a_y,a_z,b_x,b_y,b_z\n";
  char line[256];
  for (const physics::BallSample& s : trace) {
    if (s.t_s < 0.0) {
      continue;  // settling before the tape starts
    }
    std::snprintf(line, sizeof line, "%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", s.t_s, s.a[0], s.a[1],
                  s.a[2], s.b[0], s.b[1], s.b[2]);
    out << line;
  }
  return out.str();
}

nlohmann::json conditionJson(const physics::ConditionScore& c, double tape_period_s,
                             double seconds) {
  nlohmann::json runs = nlohmann::json::array();
  const double max_gap_s = kStreakGapPeriods * tape_period_s;
  int best_streak = 0;
  int best_window = 0;
  int first_window_min = -1;
  for (const physics::RunScore& r : c.runs) {
    const std::vector<physics::SwapEvent>& events = r.count.events;
    const physics::SwapStreak streak = physics::longestStreak(events, max_gap_s);
    const double run_end_s = r.count.dropped ? r.count.drop_t_s : seconds;
    const physics::SwapWindow window = physics::busiestWindow(events, kTargetWindowS, run_end_s);
    // The events stop at a drop: a dropped run's first minute ends there.
    const int first_window = physics::swapsBetween(events, 0.0, kTargetWindowS);
    best_streak = std::max(best_streak, streak.swaps);
    best_window = std::max(best_window, window.swaps);
    first_window_min =
        first_window_min < 0 ? first_window : std::min(first_window_min, first_window);
    runs.push_back(
        {{"perturbation", r.perturbation},
         {"conditions", r.conditions},
         {"seed", r.seed},
         {"swaps", r.count.swaps},
         {"reverse_swaps", r.count.reverse_swaps},
         {"net_turn_rad", r.count.net_turn_rad},
         {"dropped", r.count.dropped},
         {"clean", r.clean()},
         {"drop_t_s", r.count.dropped ? nlohmann::json(r.count.drop_t_s) : nullptr},
         {"drop_side",
          r.count.dropped ? nlohmann::json(physics::dropSide(r.count.drop_position_m)) : nullptr},
         {"drop_at_m", r.count.dropped ? nlohmann::json(r.count.drop_position_m) : nullptr},
         {"swaps_per_minute", r.count.swaps_per_minute},
         {"mean_swap_period_s", r.count.mean_period_s},
         {"first_swap_t_s",
          r.count.events.empty() ? nullptr : nlohmann::json(r.count.events.front().t_s)},
         {"last_swap_t_s",
          r.count.events.empty() ? nullptr : nlohmann::json(r.count.events.back().t_s)},
         {"longest_streak",
          {{"swaps", streak.swaps},
           {"start_s", streak.start_s},
           {"end_s", streak.end_s},
           {"max_gap_s", max_gap_s}}},
         {"busiest_window",
          {{"swaps", window.swaps}, {"start_s", window.start_s}, {"window_s", window.window_s}}},
         {"swaps_first_60s", first_window},
         {"start_speed_mps", r.run.start_speed_mps},
         {"placement", r.run.start == physics::StartProtocol::kPlaced
                           ? nlohmann::json{{"shift_x_m", r.run.placement.shift_x_m},
                                            {"tries", r.run.placement.tries},
                                            {"resting", r.run.placement.resting},
                                            {"raised_m", r.run.placement.raised_m}}
                           : nullptr},
         {"tracking_rms_rad", r.run.tracking_rms_rad},
         {"tracking_max_rad", r.run.tracking_max_rad},
         {"max_penetration_m", r.run.max_penetration_m},
         {"state", r.run.final_state},
         {"diverged", r.run.diverged},
         {"fault", r.run.fault},
         {"fault_actuator",
          r.run.fault_actuator.empty() ? nullptr : nlohmann::json(r.run.fault_actuator)}});
  }
  return {{"condition", c.condition},
          {"swaps", c.swaps},
          {"drops", c.drops},
          {"runs", c.runs.size()},
          {"clean_runs", c.clean_runs},
          {"clean_fraction",
           c.runs.empty() ? 0.0
                          : static_cast<double>(c.clean_runs) / static_cast<double>(c.runs.size())},
          {"perturbations", c.perturbations},
          {"clean_perturbations", c.clean_perturbations},
          {"reference_swaps", c.reference_swaps},
          {"required_swaps", c.required_swaps},
          {"swaps_per_minute", c.swaps_per_minute},
          {"tracking_rms_rad", c.tracking_rms_rad},
          {"tracking_max_rad", c.tracking_max_rad},
          {"longest_streak_swaps", best_streak},
          {"busiest_window_swaps", best_window},
          {"swaps_first_60s_min", std::max(0, first_window_min)},
          {"simulated_s", c.simulated_s},
          {"wall_s", c.wall_s},
          {"cpu_s", c.cpu_s},
          {"per_run", runs}};
}

int run(const SwapBenchOptions& o) {
  physics::BenchModel model;
  host::Recording tape;
  std::vector<physics::TapeCondition> conditions;
  std::vector<physics::Perturbation> suite;
  std::optional<traj::PrepareOptions> improved;
  physics::PlaybackLeadIn lead_in;
  try {
    model = physics::loadBenchModel(o.robot, o.timestep_s);
    tape = host::readRecording(o.tape);
    (void)physics::actuatorTape(tape, model.robot, o.tape);  // every column an actuator
    if (o.improved) {
      const std::optional<physics::ImprovedPlayback> playback =
          physics::improvedPlayback(tape, o.tape);
      if (!playback) {
        throw host::InputError(host::locate(
            o.tape, 0,
            "no '# swap-improve:' line, so no preparation for --improved (swap-improve "
            "writes it into the tapes it improves)"));
      }
      improved = playback->prepare;
      lead_in = playback->lead_in;  // the tape is played as it was judged
    }
    lead_in.seconds = o.lead_in_s.value_or(lead_in.seconds);
    lead_in.from_rate = o.lead_in_from.value_or(lead_in.from_rate);
    try {
      physics::checkLeadIn(lead_in);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("--lead-in-s / --lead-in-from: " + std::string(e.what()));
    }
    const double alpha = o.speedup > 0.0 ? o.speedup : improved ? improved->speedup : 0.0;
    if (o.ablate_kicks && alpha <= 0.0) {
      throw std::invalid_argument("--ablate-kicks needs --speedup or --improved");
    }
    if (alpha > 0.0) {
      // A tape swap-improve --no-kicks wrote ("kicks off") was judged without
      // its kicks: --improved plays that, and --ablate-kicks adds it with them.
      const bool judged_with_kicks = !improved || improved->kicks;
      if (judged_with_kicks || o.ablate_kicks) {
        conditions.push_back(physics::preparedCondition(alpha));
      }
      if (!judged_with_kicks || o.ablate_kicks) {
        physics::TapeCondition no_kicks = physics::preparedCondition(alpha);
        no_kicks.name += "_no_kicks";
        no_kicks.prepare.kicks = false;
        conditions.push_back(no_kicks);
      }
    } else {
      conditions = physics::studyConditions(o.alphas);
    }
    for (physics::TapeCondition& c : conditions) {
      c.prepare.kick_threshold_rad = o.kick_threshold_deg * traj::kRadPerDeg;
      // Explicit options first, then the tape's swap-improve line, then
      // prepare's defaults.
      const traj::PrepareOptions defaults = improved.value_or(c.prepare);
      c.prepare.sigma2_s2 = o.sigma2_s2.value_or(defaults.sigma2_s2);
      c.prepare.kernels_per_s = o.kernels_per_s.value_or(defaults.kernels_per_s);
      c.prepare.loop_blend_s = o.loop_blend_s.value_or(defaults.loop_blend_s);
    }
    suite = o.nominal ? physics::nominalSuite()
                      : physics::perturbationSuite(o.suite, o.held_out ? 1 : 0);
    if (!o.only.empty()) {
      if (o.nominal) {
        throw std::invalid_argument("--only picks perturbations of the suite; --nominal has none");
      }
      std::vector<physics::Perturbation> kept;
      for (const std::string& name : o.only) {
        const auto it =
            std::find_if(suite.begin(), suite.end(),
                         [&](const physics::Perturbation& p) { return p.name == name; });
        if (it == suite.end()) {
          throw std::invalid_argument("--only: no perturbation '" + name + "' in the suite of " +
                                      std::to_string(suite.size()));
        }
        kept.push_back(*it);
      }
      suite = kept;
    }
  } catch (const hal::ConfigError& e) {
    std::cerr << "swap-bench: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const host::InputError& e) {
    std::cerr << "swap-bench: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "swap-bench: " << e.what() << "\n";
    return kExitBadInput;
  }
  physics::RunOptions run_options;
  run_options.seconds = o.seconds;
  run_options.lead_in = lead_in;
  try {
    run_options.start = physics::parseStartProtocol(o.start_protocol);
  } catch (const std::invalid_argument& e) {
    std::cerr << "swap-bench: --start-protocol: " << e.what() << "\n";
    return kExitBadInput;
  }
  const int seeds = o.nominal ? 1 : o.seeds;
  nlohmann::json out;
  out["tape"] = o.tape;
  out["seconds"] = o.seconds;
  out["seeds"] = seeds;
  out["first_seed"] = o.first_seed;
  out["suite"] = o.nominal ? "nominal" : std::to_string(suite.size());
  out["held_out"] = o.held_out;
  out["kick_threshold_deg"] = o.kick_threshold_deg;
  const traj::PrepareOptions& prepared_with = conditions.front().prepare;
  out["prepare"] = {{"sigma2_s2", prepared_with.sigma2_s2},
                    {"kernels_per_s", prepared_with.kernels_per_s},
                    {"loop_blend_s", prepared_with.loop_blend_s},
                    {"improved", improved.has_value()}};
  out["start_protocol"] = physics::toString(run_options.start);
  // null without one: the reported mean swap period includes a lead-in's
  // slower first swaps, the conditions' tape_period_s is the loop's.
  out["lead_in"] = lead_in.active() ? nlohmann::json{{"seconds", lead_in.seconds},
                                                     {"from_rate", lead_in.from_rate},
                                                     {"lag_s", physics::leadInLagS(lead_in)}}
                                    : nlohmann::json(nullptr);
  nlohmann::json per_condition = nlohmann::json::array();
  int swaps = 0;
  int drops = 0;
  double simulated = 0.0;
  double wall = 0.0;
  double cpu = 0.0;
  bool trace_written = false;
  for (const physics::TapeCondition& c : conditions) {
    physics::ConditionScore score;
    double tape_period_s = 0.0;
    nlohmann::json kicks = nlohmann::json::array();
    try {
      // The kicks prepare finds at this threshold (kept, or taken out with
      // --no-kicks): what the kick ablation ablates.
      for (const traj::PlacedKick& k :
           traj::prepareRecording(tape, o.tape, c.prepare, false).trajectory.kicks) {
        kicks.push_back({{"joint", tape.columns.at(static_cast<std::size_t>(k.kick.joint))},
                         {"amplitude_deg", k.kick.amplitudeRad() / traj::kRadPerDeg},
                         {"start_s", k.start_s}});
      }
      const physics::ActuatorTape prepared = physics::prepareForBench(tape, o.tape, c, model.robot);
      tape_period_s = prepared.periodS();
      score = physics::scoreCondition(model, prepared, c.name, suite, seeds, run_options,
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
    std::fprintf(
        stderr,
        "swap-bench: %-16s swaps %4d  drops %3d  clean (no drop, >= %d swaps) %3d/%zu runs, "
        "%2d/%d perturbations  %.1f swaps/min  tracking rms %.2f mrad  (%.0f s simulated in "
        "%.1f s wall, %.1f s CPU: %.1fx real time on the CPU)\n",
        c.name.c_str(), score.swaps, score.drops, score.required_swaps, score.clean_runs,
        score.runs.size(), score.clean_perturbations, score.perturbations, score.swaps_per_minute,
        score.tracking_rms_rad * 1e3, score.simulated_s, score.wall_s, score.cpu_s,
        score.cpu_s > 0 ? score.simulated_s / score.cpu_s : 0.0);
    swaps += score.swaps;
    drops += score.drops;
    simulated += score.simulated_s;
    wall += score.wall_s;
    cpu += score.cpu_s;
    per_condition.push_back(conditionJson(score, tape_period_s, o.seconds));
    per_condition.back()["kicks_found"] = kicks;
    per_condition.back()["kicks_kept"] = c.prepare.kicks ? kicks.size() : 0;
  }
  out["swaps"] = swaps;
  out["drops"] = drops;
  out["conditions"] = per_condition;
  out["simulated_s"] = simulated;
  out["wall_s"] = wall;
  out["cpu_s"] = cpu;
  out["real_time_factor"] = wall > 0 ? simulated / wall : 0.0;
  out["cpu_real_time_factor"] = cpu > 0 ? simulated / cpu : 0.0;
  out["timestep_s"] = model.physics.timestep_s;
  if (!o.plot.empty()) {
    std::vector<physics::SpeedupPoint> points;
    for (const nlohmann::json& c : per_condition) {
      const std::string name = c.at("condition");
      // smooth_kicks is the sweep's alpha = 1 (the same preparation).
      const bool at_one = name == "smooth_kicks";
      if ((name.rfind("speedup_", 0) != 0 && !at_one) || name.ends_with("_no_kicks")) {
        continue;  // the sweep's points only
      }
      const double alpha = at_one ? 1.0 : std::stod(name.substr(8));
      if (at_one && std::find(o.alphas.begin(), o.alphas.end(), 1.0) != o.alphas.end()) {
        continue;  // the sweep has its own
      }
      const double runs = c.at("runs").get<double>();
      points.push_back({alpha, c.at("swaps_per_minute").get<double>(),
                        runs > 0 ? c.at("clean_runs").get<double>() / runs : 0.0});
    }
    std::sort(points.begin(), points.end(),
              [](const auto& a, const auto& b) { return a.alpha < b.alpha; });
    try {
      physics::plotSpeedup(points, "swap-bench " + o.tape + ": swaps per minute against alpha",
                           o.plot);
    } catch (const std::invalid_argument& e) {
      std::cerr << "swap-bench: --plot: " << e.what() << "\n";
      return kExitBadInput;
    } catch (const std::runtime_error& e) {
      std::cerr << "swap-bench: --plot: " << e.what() << "\n";
      return kExitFailed;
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
