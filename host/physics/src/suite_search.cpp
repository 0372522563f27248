#include "skillsynth/host/physics/suite_search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/learn/cma_es.hpp"

namespace skillsynth::host::physics {
namespace {

// A run whose balls could not be set down (no room in the candidate's first
// posture) is scored as balls lost at t = 0 as well as a fault, so no search
// can prefer a posture that leaves no place for them to one that drops them.
SwapCount countRun(const RunResult& r) {
  SwapCount c = countSwaps(r.trace, 0.0);
  if (r.fault == kNoPlacementFault) {
    c.dropped = true;
    c.drop_t_s = 0.0;
  }
  return c;
}

}  // namespace

SuiteValidation validateOnSuite(const BenchModel& model, const ActuatorTape& tape,
                                const std::vector<Perturbation>& suite, int seeds, double seconds,
                                double* simulated_s, const RunOptions& run_base) {
  SuiteValidation v;
  std::vector<Perturbation> all = nominalSuite();
  for (const Perturbation& p : suite) {
    if (p.name != "nominal") {  // a nominal-only pool: play it once
      all.push_back(p);
    }
  }
  v.runs = static_cast<int>(all.size()) * seeds;
  if (tape.samples.empty()) {
    return v;
  }
  RunOptions run = run_base;
  run.seconds = seconds;
  v.min_swaps = std::numeric_limits<int>::max();
  double spm = 0.0;
  double period = 0.0;
  int periods = 0;
  for (const Perturbation& p : all) {
    for (int s = 1; s <= seeds; ++s) {
      const RunResult r = runBench(model, tape, seededConditions(p, s), run);
      if (simulated_s != nullptr) {
        *simulated_s += r.simulated_s;
      }
      const SwapCount c = countRun(r);
      if (p.name == "nominal" && s == 1) {  // played first: the reference
        v.reference_swaps = c.swaps;
      }
      if (c.dropped || r.fault != "none" || r.diverged ||
          c.swaps < requiredSwaps(v.reference_swaps)) {
        continue;
      }
      ++v.clean_runs;
      v.swaps += c.swaps;
      v.min_swaps = std::min(v.min_swaps, c.swaps);
      spm += c.swaps_per_minute;
      if (c.mean_period_s > 0.0) {
        period += c.mean_period_s;
        ++periods;
      }
    }
  }
  if (v.clean_runs == 0) {
    v.min_swaps = 0;
  } else {
    v.swaps_per_minute = spm / v.clean_runs;
  }
  v.mean_period_s = periods > 0 ? period / periods : 0.0;
  return v;
}

double weightedRunMean(const std::vector<std::string>& names, const std::vector<double>& scores,
                       const std::map<std::string, double>& weights) {
  if (names.size() != scores.size() || scores.empty()) {
    throw std::invalid_argument("weightedRunMean: " + std::to_string(names.size()) + " names for " +
                                std::to_string(scores.size()) + " scores");
  }
  double sum = 0.0;
  double total = 0.0;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    const auto it = weights.find(names[i]);
    const double w = it != weights.end() ? it->second : 1.0;
    sum += w * scores[i];
    total += w;
  }
  return sum / total;
}

namespace {

bool inSuite(const std::string& name, const std::vector<Perturbation>& suite) {
  return name == "nominal" || std::any_of(suite.begin(), suite.end(),
                                          [&](const Perturbation& p) { return p.name == name; });
}

}  // namespace

void parseConditionWeight(const std::string& text, const std::vector<Perturbation>& suite,
                          std::map<std::string, double>& weights) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--weight '" + text + "': expected NAME=W, e.g. ball_styrofoam=3");
  }
  const std::string name = text.substr(0, eq);
  const std::string value = text.substr(eq + 1);
  if (!inSuite(name, suite)) {
    throw InputError("--weight '" + text + "': '" + name +
                     "' is not the nominal condition nor a perturbation of the suite");
  }
  char* end = nullptr;
  const double w = std::strtod(value.c_str(), &end);
  if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(w) || w <= 0.0) {
    throw InputError("--weight '" + text + "': the weight '" + value +
                     "' must be a positive number");
  }
  weights[name] = w;
}

SuiteSearchResult searchOverSuite(const BenchModel& model, const SuiteSearchOptions& options,
                                  const SuiteSearchProblem& problem,
                                  const std::function<void(const SuiteSearchProgress&)>& progress) {
  if (options.per_evaluation < 1 || options.validate_every < 1 || options.validate_seeds < 1 ||
      options.suite.empty()) {
    throw std::invalid_argument(
        "suite search: per_evaluation, validate_every and validate_seeds must be >= 1 and the "
        "suite non-empty");
  }
  if (options.x0.size() == 0 || options.lower.size() != options.x0.size() ||
      options.upper.size() != options.x0.size()) {
    throw std::invalid_argument("suite search: x0 has " + std::to_string(options.x0.size()) +
                                " parameters, the box " + std::to_string(options.lower.size()));
  }
  for (const auto& [name, w] : options.weights) {
    if (!inSuite(name, options.suite) || !std::isfinite(w) || w <= 0.0) {
      throw std::invalid_argument("suite search: weight " + std::to_string(w) + " for '" + name +
                                  "': must be > 0 and name the nominal condition or one of the "
                                  "suite");
    }
  }
  const Eigen::VectorXd& lower = options.lower;
  const Eigen::VectorXd& upper = options.upper;
  const Eigen::VectorXd width = (upper - lower).cwiseMax(1e-12);
  const Eigen::VectorXd x0 = options.x0.cwiseMax(lower).cwiseMin(upper);
  const int lambda = options.population > 0
                         ? options.population
                         : learn::defaultCmaPopulation(static_cast<int>(x0.size()));
  learn::CmaEs es(x0, options.sigma0, lambda, options.seed);

  const auto wall0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  };
  SuiteSearchResult result;
  double simulated = 0.0;
  result.best_x = x0;
  result.best = validateOnSuite(model, problem.tape(x0), options.suite, options.validate_seeds,
                                options.validate_s, &simulated, options.run_base);
  if (progress) {
    SuiteSearchProgress p0;  // generation 0: the start, validated
    p0.budget = options.budget;
    p0.sigma = options.sigma0;
    p0.validated = true;
    p0.validation = result.best;
    p0.best = result.best;
    p0.best_x = x0;
    p0.mean = x0;
    p0.wall_s = elapsed();
    p0.simulated_s = simulated;
    progress(p0);
  }
  RunOptions run = options.run_base;
  run.seconds = options.run_s;
  const auto pool = static_cast<int>(options.suite.size());
  int next_in_pool = 0;
  int generation = 0;
  Eigen::VectorXd f(lambda);
  Eigen::VectorXd draw;  // the best since the last validation
  double draw_f = std::numeric_limits<double>::infinity();
  while (result.evaluations + lambda <= options.budget) {
    ++generation;
    SuiteSearchProgress p;
    std::vector<RunConditions> conditions{seededConditions(nominalSuite().front(), generation)};
    p.conditions.push_back("nominal");
    for (int k = 1; k < std::min(options.per_evaluation, pool + 1); ++k) {
      const Perturbation& pert = options.suite[static_cast<std::size_t>(next_in_pool)];
      next_in_pool = (next_in_pool + 1) % pool;
      conditions.push_back(seededConditions(pert, generation));
      p.conditions.push_back(pert.name);
    }
    const Eigen::MatrixXd& candidates = es.ask();
    double best_f = std::numeric_limits<double>::infinity();
    double sum_f = 0.0;
    for (int k = 0; k < lambda; ++k) {
      // Hansen's tutorial B.3, as minimizeCmaEs does: evaluate the projection
      // onto the box, penalise the distance, tell the unrepaired draw.
      const Eigen::VectorXd repaired = candidates.col(k).cwiseMax(lower).cwiseMin(upper);
      const double penalty =
          1e4 * (candidates.col(k) - repaired).cwiseQuotient(width).squaredNorm();
      const ActuatorTape tape = problem.tape(repaired);
      double value = 10.0;  // refused: worse than any drop
      if (!tape.samples.empty()) {
        std::vector<double> scores;
        for (const RunConditions& c : conditions) {
          const RunResult r = runBench(model, tape, c, run);
          simulated += r.simulated_s;
          scores.push_back(problem.run_score(countRun(r), r, run.seconds, tape.periodS()));
        }
        value = weightedRunMean(p.conditions, scores, options.weights);
      }
      best_f = std::min(best_f, value);
      sum_f += value;
      if (value < draw_f) {
        draw_f = value;
        draw = repaired;
      }
      f[k] = value + penalty;
    }
    es.tell(f);
    result.evaluations += lambda;
    p.generation = generation;
    p.evaluations = result.evaluations;
    p.budget = options.budget;
    p.generation_best_f = best_f;
    p.generation_mean_f = sum_f / lambda;
    p.sigma = es.sigma();
    p.mean = es.mean().cwiseMax(lower).cwiseMin(upper);
    const bool last = result.evaluations + lambda > options.budget;
    if (generation % options.validate_every == 0 || last) {
      p.validated = true;
      p.validation =
          validateOnSuite(model, problem.tape(p.mean), options.suite, options.validate_seeds,
                          options.validate_s, &simulated, options.run_base);
      if (p.validation.merit() > result.best.merit()) {
        result.best = p.validation;
        result.best_x = p.mean;
      }
      if (options.validate_best_draw && draw.size() > 0) {
        p.draw_validated = true;
        p.draw = draw;
        p.draw_f = draw_f;
        p.draw_validation =
            validateOnSuite(model, problem.tape(draw), options.suite, options.validate_seeds,
                            options.validate_s, &simulated, options.run_base);
        if (p.draw_validation.merit() > result.best.merit()) {
          result.best = p.draw_validation;
          result.best_x = draw;
        }
      }
      draw.resize(0);
      draw_f = std::numeric_limits<double>::infinity();
    }
    p.best = result.best;
    p.best_x = result.best_x;
    p.wall_s = elapsed();
    p.simulated_s = simulated;
    if (progress) {
      progress(p);
    }
  }
  result.generations = generation;
  result.wall_s = elapsed();
  result.simulated_s = simulated;
  return result;
}

}  // namespace skillsynth::host::physics
