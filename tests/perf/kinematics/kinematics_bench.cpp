// Kinematics benchmarks. Each solver runs over a fixed set of random reachable
// targets; every call is timed individually so the counters report p50/p99
// (us) next to Google Benchmark's mean, plus accuracy and success rate.
//
//   build/kin-rel/tests/perf/kinematics/kinematics_bench
//
// Success everywhere: position error < 1e-6 m and orientation error < 1e-6 rad.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "skillsynth/host/kinematics/chain_ik.hpp"
#include "skillsynth/host/kinematics/finger_ik_table.hpp"
#include "skillsynth/host/kinematics/kinematics_config.hpp"
#include "skillsynth/host/kinematics/ur_ik.hpp"

namespace kin = skillsynth::host::kinematics;

namespace {

constexpr int kTargets = 2000;
constexpr double kTolerance = 1e-6;

struct Timings {
  std::vector<double> us;
  void add(std::chrono::steady_clock::duration d) {
    us.push_back(std::chrono::duration<double, std::micro>(d).count());
  }
  void report(benchmark::State& state) {
    if (us.empty()) {
      return;
    }
    std::sort(us.begin(), us.end());
    state.counters["p50_us"] = us[us.size() / 2];
    state.counters["p99_us"] = us[us.size() * 99 / 100];
  }
};

const kin::RobotKinematics& robot(const char* name) {
  static std::map<std::string, kin::RobotKinematics> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    it = cache.emplace(name, kin::loadRobotKinematics(std::string("config/") + name + ".yaml"))
             .first;
  }
  return it->second;
}

// ---------------------------------------------------------------- Gifu finger

const kin::FingerIkTable& fingerTable() {
  static const kin::FingerIkTable table(robot("gifu_hand").hand.finger,
                                        robot("gifu_hand").hand.table);
  return table;
}

const std::vector<Eigen::Vector3d>& fingerTargets() {
  static const std::vector<Eigen::Vector3d> targets = [] {
    const kin::FingerGeometry& g = robot("gifu_hand").hand.finger;
    std::mt19937 rng(1);
    std::vector<Eigen::Vector3d> out;
    for (int i = 0; i < kTargets; ++i) {
      Eigen::Vector3d q;
      for (int k = 0; k < 3; ++k) {
        q[k] = std::uniform_real_distribution<double>(g.lower_rad[k], g.upper_rad[k])(rng);
      }
      out.push_back(kin::fingerTip(g, q));
    }
    return out;
  }();
  return targets;
}

void BM_GifuTableBuild(benchmark::State& state) {
  const kin::GifuHandKinematics& hand = robot("gifu_hand").hand;
  std::size_t bytes = 0;
  std::size_t entries = 0;
  for (auto _ : state) {
    const kin::FingerIkTable table(hand.finger, hand.table);
    bytes = table.memoryBytes();
    entries = table.size();
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["entries"] = static_cast<double>(entries);
  state.counters["memory_MB"] = static_cast<double>(bytes) / 1e6;
}
BENCHMARK(BM_GifuTableBuild)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_GifuRefinedIk(benchmark::State& state) {
  const kin::FingerIkTable& table = fingerTable();
  const auto& targets = fingerTargets();
  Timings timings;
  double worst_m = 0.0;
  std::size_t i = 0;
  std::size_t solved = 0;
  std::size_t calls = 0;
  for (auto _ : state) {
    const Eigen::Vector3d& target = targets[i++ % targets.size()];
    const auto t0 = std::chrono::steady_clock::now();
    const kin::FingerIkResult r = table.solve(target);
    timings.add(std::chrono::steady_clock::now() - t0);
    worst_m = std::max(worst_m, r.error_m);
    solved += r.reachable ? 1 : 0;
    ++calls;
  }
  timings.report(state);
  state.counters["max_error_mm"] = worst_m * 1e3;
  state.counters["success"] = static_cast<double>(solved) / static_cast<double>(calls);
}
BENCHMARK(BM_GifuRefinedIk);

void BM_GifuTableOnly(benchmark::State& state) {
  const kin::FingerIkTable& table = fingerTable();
  const auto& targets = fingerTargets();
  Timings timings;
  double worst_m = 0.0;
  double sum_m = 0.0;
  std::size_t i = 0;
  std::size_t calls = 0;
  for (auto _ : state) {
    const Eigen::Vector3d& target = targets[i++ % targets.size()];
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t index = table.nearest(target);
    timings.add(std::chrono::steady_clock::now() - t0);
    benchmark::DoNotOptimize(index);
    // Accuracy of the table alone: the tip of the entry's angles.
    const double e = (kin::fingerTip(table.geometry(), table.anglesOf(index)) - target).norm();
    worst_m = std::max(worst_m, e);
    sum_m += e;
    ++calls;
  }
  timings.report(state);
  state.counters["max_error_mm"] = worst_m * 1e3;
  state.counters["mean_error_mm"] = sum_m / static_cast<double>(calls) * 1e3;
}
BENCHMARK(BM_GifuTableOnly);

void BM_GifuIterativeDlsFixedSeed(benchmark::State& state) {
  const kin::FingerGeometry& g = robot("gifu_hand").hand.finger;
  const auto& targets = fingerTargets();
  const Eigen::Vector3d seed = (g.lower_rad + g.upper_rad) / 2;
  kin::FingerRefineOptions options;
  options.max_iterations = 100;
  Timings timings;
  std::size_t i = 0;
  std::size_t solved = 0;
  std::size_t calls = 0;
  for (auto _ : state) {
    const Eigen::Vector3d& target = targets[i++ % targets.size()];
    const auto t0 = std::chrono::steady_clock::now();
    const kin::FingerIkResult r = kin::solveFingerIterative(g, target, seed, options);
    timings.add(std::chrono::steady_clock::now() - t0);
    solved += r.reachable ? 1 : 0;
    ++calls;
  }
  timings.report(state);
  state.counters["success"] = static_cast<double>(solved) / static_cast<double>(calls);
}
BENCHMARK(BM_GifuIterativeDlsFixedSeed);

// ---------------------------------------------------------------- arms

struct ArmCase {
  std::vector<kin::Pose> targets;
  kin::JointVector seed;
};

const ArmCase& armCase(const char* name) {
  static std::map<std::string, ArmCase> cache;
  auto it = cache.find(name);
  if (it != cache.end()) {
    return it->second;
  }
  const kin::DhChain& chain = robot(name).chain;
  ArmCase c;
  std::mt19937 rng(2);
  for (int i = 0; i < kTargets; ++i) {
    kin::JointVector q(chain.dof());
    for (int k = 0; k < chain.dof(); ++k) {
      const double lo = std::max(chain.lower()[k], -3.0);
      const double hi = std::min(chain.upper()[k], 3.0);
      q[k] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    c.targets.push_back(chain.forward(q));
  }
  // A fixed, non-singular seed shared by our LM and KDL's LMA.
  c.seed = kin::JointVector::Zero(chain.dof());
  if (chain.dof() == 6) {
    c.seed << 0.0, -1.5, 1.5, -1.5, -1.5, 0.0;
  } else {
    c.seed << 0.0, 0.5, 0.0, -1.0, 0.0, 0.5, 0.0;
  }
  return cache.emplace(name, std::move(c)).first->second;
}

bool close(const kin::Pose& a, const kin::Pose& b) {
  return (a.translation() - b.translation()).norm() < kTolerance &&
         kin::rotationDistance(a.linear(), b.linear()) < kTolerance;
}

void BM_Ur5AnalyticIkNearest(benchmark::State& state) {
  const kin::DhChain& chain = robot("ur5").chain;
  const kin::UrKinematics ur(chain);
  const ArmCase& c = armCase("ur5");
  const kin::UrJoints seed = c.seed.head<6>();
  Timings timings;
  std::size_t i = 0;
  std::size_t solved = 0;
  std::size_t calls = 0;
  for (auto _ : state) {
    const kin::Pose& target = c.targets[i++ % c.targets.size()];
    const auto t0 = std::chrono::steady_clock::now();
    const auto q = ur.solveNearest(target, seed);
    timings.add(std::chrono::steady_clock::now() - t0);
    solved += q && close(chain.forward(kin::JointVector(*q)), target) ? 1 : 0;
    ++calls;
  }
  timings.report(state);
  state.counters["success"] = static_cast<double>(solved) / static_cast<double>(calls);
}
BENCHMARK(BM_Ur5AnalyticIkNearest);

void BM_Ur5AnalyticIkAll(benchmark::State& state) {
  const kin::UrKinematics ur(robot("ur5").chain);
  const ArmCase& c = armCase("ur5");
  Timings timings;
  std::size_t i = 0;
  for (auto _ : state) {
    const kin::Pose& target = c.targets[i++ % c.targets.size()];
    const auto t0 = std::chrono::steady_clock::now();
    const kin::UrSolutions all = ur.solveAll(target);
    timings.add(std::chrono::steady_clock::now() - t0);
    benchmark::DoNotOptimize(all.count);
  }
  timings.report(state);
}
BENCHMARK(BM_Ur5AnalyticIkAll);

void ourLm(benchmark::State& state, const char* name) {
  const kin::DhChain& chain = robot(name).chain;
  const ArmCase& c = armCase(name);
  const kin::ChainIkSolver solver(chain, kin::ChainIkOptions{});
  Timings timings;
  std::size_t i = 0;
  std::size_t solved = 0;
  std::size_t calls = 0;
  for (auto _ : state) {
    const kin::Pose& target = c.targets[i++ % c.targets.size()];
    const auto t0 = std::chrono::steady_clock::now();
    const kin::ChainIkResult r = solver.solve(target, c.seed);
    timings.add(std::chrono::steady_clock::now() - t0);
    solved += r.success && close(chain.forward(r.q), target) ? 1 : 0;
    ++calls;
  }
  timings.report(state);
  state.counters["success"] = static_cast<double>(solved) / static_cast<double>(calls);
}

KDL::Chain kdlChain(const kin::DhChain& chain) {
  KDL::Chain out;
  for (const kin::DhJoint& j : chain.joints()) {
    out.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ),
                                KDL::Frame::DH(j.a_m, j.alpha_rad, j.d_m, j.theta_offset_rad)));
  }
  return out;
}

kin::Pose fromKdl(const KDL::Frame& f) {
  kin::Pose p = kin::Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) {
      p.linear()(r, k) = f.M(static_cast<unsigned>(r), static_cast<unsigned>(k));
    }
    p.translation()[r] = f.p(r);
  }
  return p;
}

void kdlLma(benchmark::State& state, const char* name) {
  const kin::DhChain& chain = robot(name).chain;
  const ArmCase& c = armCase(name);
  const KDL::Chain kdl = kdlChain(chain);
  KDL::ChainFkSolverPos_recursive fk(kdl);
  // Same weighting as ours (orientation weight 0.2 m/rad), tight tolerance so
  // that a converged answer meets our 1e-6 criterion.
  Eigen::Matrix<double, 6, 1> weights;
  weights << 1, 1, 1, 0.2, 0.2, 0.2;
  KDL::ChainIkSolverPos_LMA ik(kdl, weights, 1e-12, 500, 1e-15);
  const auto n = static_cast<unsigned>(chain.dof());
  KDL::JntArray seed(n);
  KDL::JntArray q(n);
  for (unsigned k = 0; k < n; ++k) {
    seed(k) = c.seed[static_cast<int>(k)];
  }
  {
    // Same FK as ours, or the comparison is void.
    KDL::Frame f;
    fk.JntToCart(seed, f);
    if (!close(fromKdl(f), chain.forward(c.seed))) {
      state.SkipWithError("KDL chain and DhChain disagree");
      return;
    }
  }
  Timings timings;
  std::size_t i = 0;
  std::size_t solved = 0;
  std::size_t in_limits = 0;
  std::size_t calls = 0;
  for (auto _ : state) {
    const kin::Pose& target = c.targets[i++ % c.targets.size()];
    KDL::Frame goal;
    for (int r = 0; r < 3; ++r) {
      for (int k = 0; k < 3; ++k) {
        goal.M(static_cast<unsigned>(r), static_cast<unsigned>(k)) = target.linear()(r, k);
      }
      goal.p(r) = target.translation()[r];
    }
    const auto t0 = std::chrono::steady_clock::now();
    ik.CartToJnt(seed, goal, q);
    timings.add(std::chrono::steady_clock::now() - t0);
    KDL::Frame reached;
    fk.JntToCart(q, reached);
    if (close(fromKdl(reached), target)) {
      ++solved;
      kin::JointVector qq(chain.dof());
      for (unsigned k = 0; k < n; ++k) {
        qq[static_cast<int>(k)] = q(k);
      }
      in_limits += chain.withinLimits(qq) ? 1 : 0;
    }
    ++calls;
  }
  timings.report(state);
  state.counters["success"] = static_cast<double>(solved) / static_cast<double>(calls);
  // LMA knows no joint limits: how many of its answers a limited arm could use.
  state.counters["success_in_limits"] = static_cast<double>(in_limits) / static_cast<double>(calls);
}

void BM_Ur5OurLm(benchmark::State& state) {
  ourLm(state, "ur5");
}
void BM_Ur5KdlLma(benchmark::State& state) {
  kdlLma(state, "ur5");
}
void BM_Iiwa7OurLm(benchmark::State& state) {
  ourLm(state, "iiwa7");
}
void BM_Iiwa7KdlLma(benchmark::State& state) {
  kdlLma(state, "iiwa7");
}
void BM_Iiwa14OurLm(benchmark::State& state) {
  ourLm(state, "iiwa14");
}
BENCHMARK(BM_Ur5OurLm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Ur5KdlLma)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Iiwa7OurLm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Iiwa7KdlLma)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Iiwa14OurLm)->Unit(benchmark::kMicrosecond);

}  // namespace
