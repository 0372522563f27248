// Evaluations CMA-ES needs to reach f <= 1e-8 on the 10-D sphere, ellipsoid
// (condition 1e6) and Rosenbrock from x0 = 0.5, sigma0 = 0.5 with the default
// population, median over seeds 1..N (21 by default), beside the reference
// medians of Hansen's purecma quoted in issue 15.
//
//   cma_es_table [--seeds N] [--json]
//
// Exit 1 when a median is more than 10 % off the reference. A run that misses
// the target counts as infinitely many evaluations in the median; min and max
// are over the runs that reached it.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "skillsynth/host/learn/cma_es.hpp"
#include "skillsynth/host/learn/test_functions.hpp"

namespace {

using skillsynth::host::learn::CmaEsOptions;

struct Problem {
  const char* name;
  double (*f)(const Eigen::VectorXd&);
  double reference_median;  // purecma, issue 15
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 21;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--seeds") == 0 && i + 1 < argc) {
      seeds = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--json") == 0) {
      json = true;
    } else {
      std::cerr << "usage: cma_es_table [--seeds N] [--json]\n";
      return 2;
    }
  }
  if (seeds < 1) {
    std::cerr << "cma_es_table: --seeds must be >= 1\n";
    return 2;
  }
  const Problem problems[] = {
      {"sphere", skillsynth::host::learn::sphereFunction, 1370.0},
      {"ellipsoid", skillsynth::host::learn::ellipsoidFunction, 5780.0},
      {"rosenbrock", skillsynth::host::learn::rosenbrockFunction, 6050.0},
  };
  constexpr int kDim = 10;
  bool ok = true;
  nlohmann::json out;
  out["dimension"] = kDim;
  out["seeds"] = seeds;
  out["target_f"] = 1e-8;
  if (!json) {
    std::printf("CMA-ES, n = %d, x0 = 0.5, sigma0 = 0.5, lambda = %d, to f <= 1e-8, %d seeds\n",
                kDim, skillsynth::host::learn::defaultCmaPopulation(kDim), seeds);
    std::printf("%-11s %9s %9s %9s %9s %7s %8s %9s\n", "function", "median", "min", "max",
                "reference", "ratio", "misses", "ms/run");
  }
  for (const auto& p : problems) {
    std::vector<double> evals;
    int misses = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int s = 1; s <= seeds; ++s) {
      CmaEsOptions o;
      o.sigma0 = 0.5;
      o.seed = static_cast<std::uint64_t>(s);
      o.target_f = 1e-8;
      const auto r =
          skillsynth::host::learn::minimizeCmaEs(p.f, Eigen::VectorXd::Constant(kDim, 0.5), o);
      // A run that misses the target (Rosenbrock's local minimum) counts as
      // infinitely many evaluations, so the median stays honest.
      if (r.best_f <= 1e-8) {
        evals.push_back(static_cast<double>(r.evaluations_at_best));
      } else {
        evals.push_back(std::numeric_limits<double>::infinity());
        ++misses;
      }
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
        seeds;
    const double med = evals.empty() ? 0.0 : median(evals);
    const double ratio = med / p.reference_median;
    ok = ok && std::abs(ratio - 1.0) <= 0.10;
    std::vector<double> hits;
    std::copy_if(evals.begin(), evals.end(), std::back_inserter(hits),
                 [](double e) { return std::isfinite(e); });
    const double lo = hits.empty() ? 0.0 : *std::min_element(hits.begin(), hits.end());
    const double hi = hits.empty() ? 0.0 : *std::max_element(hits.begin(), hits.end());
    out["functions"][p.name] = {
        {"median_evaluations", std::isfinite(med) ? nlohmann::json(med) : nlohmann::json(nullptr)},
        {"min", lo},
        {"max", hi},
        {"reference_median", p.reference_median},
        {"ratio", ratio},
        {"misses", misses},
        {"ms_per_run", ms}};
    if (!json) {
      std::printf("%-11s %9.0f %9.0f %9.0f %9.0f %7.3f %8d %9.2f\n", p.name, med, lo, hi,
                  p.reference_median, ratio, misses, ms);
    }
  }
  out["within_10_percent"] = ok;
  if (json) {
    std::cout << out.dump() << "\n";
  }
  return ok ? 0 : 1;
}
