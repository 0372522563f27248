// Issue 5's figure: the full prepare pipeline (crop, kicks, fit, warp, kick
// superposition, loop) on a 10 s, 16-joint, 30 Hz recording with N = 60,
// target under 2 ms; and the condition number of K for the defaults.
//
//   cmake --preset default -B build/traj-rel
//   cmake --build build/traj-rel --target bench_traj_prepare
//   build/traj-rel/tests/perf/traj/bench_traj_prepare

#include <benchmark/benchmark.h>

#include <cmath>
#include <sstream>

#include "skillsynth/host/traj/gaussian_fit.hpp"
#include "skillsynth/host/traj/prepare.hpp"
#include "skillsynth/host/traj/prepare_recording.hpp"
#include "skillsynth/host/traj/synth_demo.hpp"

namespace {

using skillsynth::host::Recording;
namespace traj = skillsynth::host::traj;

// 10 s at 30 Hz (301 samples) of 16 joints: smooth motion, small ripple, two
// kicks per joint group, no idle tail (the crop keeps everything).
Recording tenSecondRecording() {
  Recording rec;
  const Eigen::Index n = 301;
  for (const auto name : traj::kGifuActuators) {
    rec.columns.push_back(skillsynth::host::columnName(name, skillsynth::host::AngleUnit::kDeg));
  }
  rec.values.resize(n, 16);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / 30.0;
    rec.t_s.push_back(t);
    for (Eigen::Index j = 0; j < 16; ++j) {
      const double jj = static_cast<double>(j);
      rec.values(i, j) = 30.0 + 15.0 * std::sin(0.8 * t + 0.4 * jj) + 3.0 * std::sin(2.3 * t + jj) +
                         0.3 * std::sin(9.0 * t * 6.28 + jj) +
                         (j % 4 == 1 && i >= 60 + 10 * j ? 7.0 : 0.0);
    }
  }
  return rec;
}

void prepareArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"alpha_x10", "loop"});
  b->Args({10, 0})->Args({25, 0})->Args({25, 1});
  b->Unit(benchmark::kMicrosecond);
}

// Steps 1-6 on rad samples: what `prepare` adds on top of reading the file.
void BM_PrepareTrajectory(benchmark::State& state) {
  const Recording rec = tenSecondRecording();
  const Eigen::VectorXd t = Eigen::Map<const Eigen::VectorXd>(rec.t_s.data(), 301);
  const Eigen::MatrixXd v = skillsynth::host::valuesRad(rec);
  traj::PrepareOptions o;
  o.speedup = static_cast<double>(state.range(0)) / 10.0;
  o.loop = state.range(1) != 0;
  std::size_t kicks = 0;
  double cond = 0.0;
  for (auto _ : state) {
    const traj::PreparedTrajectory p = traj::prepareTrajectory(t, v, o);
    benchmark::DoNotOptimize(p.values_rad.data());
    kicks = p.kicks.size();
    cond = p.fit->conditionNumber();
  }
  state.counters["kicks"] = static_cast<double>(kicks);
  state.counters["cond_K"] = cond;
}
BENCHMARK(BM_PrepareTrajectory)->Apply(prepareArgs);

// The same through the recording layer: rate check, deg <-> rad, output recording.
void BM_PrepareRecording(benchmark::State& state) {
  const Recording rec = tenSecondRecording();
  traj::PrepareOptions o;
  o.speedup = 2.5;
  o.loop = true;
  for (auto _ : state) {
    const traj::PreparedRecording p = traj::prepareRecording(rec, "bench.csv", o, false);
    benchmark::DoNotOptimize(p.output.values.data());
  }
}
BENCHMARK(BM_PrepareRecording)->Unit(benchmark::kMicrosecond);

// From CSV text to CSV text (no disk): parse, prepare, format.
void BM_PrepareCsvToCsv(benchmark::State& state) {
  const std::string text = skillsynth::host::formatRecording(tenSecondRecording());
  traj::PrepareOptions o;
  o.speedup = 2.5;
  o.loop = true;
  for (auto _ : state) {
    std::istringstream in(text);
    const Recording rec = skillsynth::host::parseRecording(in, "bench.csv");
    const traj::PreparedRecording p = traj::prepareRecording(rec, "bench.csv", o, false);
    const std::string out = skillsynth::host::formatRecording(p.output);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_PrepareCsvToCsv)->Unit(benchmark::kMicrosecond);

// The fit alone (K, SVD, pinv): the dominant cost.
void BM_GaussianFit(benchmark::State& state) {
  const Recording rec = tenSecondRecording();
  const Eigen::VectorXd t = Eigen::Map<const Eigen::VectorXd>(rec.t_s.data(), 301);
  const Eigen::MatrixXd v = skillsynth::host::valuesRad(rec);
  const auto basis = traj::GaussianBasis::uniform(state.range(0), 0.1, 10.0);
  double cond = 0.0;
  Eigen::Index rank = 0;
  for (auto _ : state) {
    const traj::GaussianFit fit = traj::fitGaussians(basis, t, v);
    benchmark::DoNotOptimize(fit.weights.data());
    cond = fit.conditionNumber();
    rank = fit.rank;
  }
  state.counters["cond_K"] = cond;
  state.counters["rank"] = static_cast<double>(rank);
}
BENCHMARK(BM_GaussianFit)->ArgName("N")->Arg(30)->Arg(60)->Arg(120)->Unit(benchmark::kMicrosecond);

}  // namespace
