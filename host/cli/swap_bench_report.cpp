#include "swap_bench_report.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "skillsynth/host/physics/playback_lead_in.hpp"
#include "skillsynth/host/physics/swap_streak.hpp"

namespace skillsynth::cli {

namespace physics = host::physics;
namespace traj = host::traj;

namespace {

// Target B: the window the study's "20 consecutive swaps in 60 s" is about.
constexpr double kTargetWindowS = 60.0;
// A swap later than this many tape periods after the one before breaks a
// streak (the tapes swap once per period: one period missed).
constexpr double kStreakGapPeriods = 1.5;

}  // namespace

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

nlohmann::json benchHeadJson(const SwapBenchOptions& o, const SwapBenchPlan& plan,
                             physics::StartProtocol start) {
  nlohmann::json out;
  out["tape"] = o.tape;
  out["seconds"] = o.seconds;
  out["seeds"] = plan.seeds;
  out["first_seed"] = o.first_seed;
  out["suite"] = o.nominal ? "nominal" : std::to_string(plan.suite.size());
  out["held_out"] = o.held_out;
  out["kick_threshold_deg"] = o.kick_threshold_deg;
  const traj::PrepareOptions& prepared_with = plan.conditions.front().prepare;
  out["prepare"] = {{"sigma2_s2", prepared_with.sigma2_s2},
                    {"kernels_per_s", prepared_with.kernels_per_s},
                    {"loop_blend_s", prepared_with.loop_blend_s},
                    {"improved", plan.improved.has_value()}};
  out["start_protocol"] = physics::toString(start);
  // null without one: the reported mean swap period includes a lead-in's
  // slower first swaps, the conditions' tape_period_s is the loop's.
  const physics::PlaybackLeadIn& lead_in = plan.lead_in;
  out["lead_in"] = lead_in.active() ? nlohmann::json{{"seconds", lead_in.seconds},
                                                     {"from_rate", lead_in.from_rate},
                                                     {"lag_s", physics::leadInLagS(lead_in)}}
                                    : nlohmann::json(nullptr);
  return out;
}

nlohmann::json kicksFoundJson(const std::vector<traj::PlacedKick>& kicks,
                              const host::Recording& tape) {
  nlohmann::json out = nlohmann::json::array();
  for (const traj::PlacedKick& k : kicks) {
    out.push_back({{"joint", tape.columns.at(static_cast<std::size_t>(k.kick.joint))},
                   {"amplitude_deg", k.kick.amplitudeRad() / traj::kRadPerDeg},
                   {"start_s", k.start_s}});
  }
  return out;
}

void BenchTotals::add(const physics::ConditionScore& c) {
  swaps += c.swaps;
  drops += c.drops;
  simulated_s += c.simulated_s;
  wall_s += c.wall_s;
  cpu_s += c.cpu_s;
}

void BenchTotals::writeTo(nlohmann::json& out) const {
  out["swaps"] = swaps;
  out["drops"] = drops;
  out["simulated_s"] = simulated_s;
  out["wall_s"] = wall_s;
  out["cpu_s"] = cpu_s;
  out["real_time_factor"] = wall_s > 0 ? simulated_s / wall_s : 0.0;
  out["cpu_real_time_factor"] = cpu_s > 0 ? simulated_s / cpu_s : 0.0;
}

std::vector<physics::SpeedupPoint> speedupPoints(const nlohmann::json& conditions,
                                                 const std::vector<double>& alphas) {
  std::vector<physics::SpeedupPoint> points;
  for (const nlohmann::json& c : conditions) {
    const std::string name = c.at("condition");
    // smooth_kicks is the sweep's alpha = 1 (the same preparation).
    const bool at_one = name == "smooth_kicks";
    if ((name.rfind("speedup_", 0) != 0 && !at_one) || name.ends_with("_no_kicks")) {
      continue;  // the sweep's points only
    }
    const double alpha = at_one ? 1.0 : std::stod(name.substr(8));
    if (at_one && std::find(alphas.begin(), alphas.end(), 1.0) != alphas.end()) {
      continue;  // the sweep has its own
    }
    const double runs = c.at("runs").get<double>();
    points.push_back({alpha, c.at("swaps_per_minute").get<double>(),
                      runs > 0 ? c.at("clean_runs").get<double>() / runs : 0.0});
  }
  std::sort(points.begin(), points.end(),
            [](const auto& a, const auto& b) { return a.alpha < b.alpha; });
  return points;
}

}  // namespace skillsynth::cli
