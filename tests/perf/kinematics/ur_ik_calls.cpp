// Calls the UR5 closed form on the benchmark's 2000 targets a fixed number of
// times, for instruction counts that do not depend on the machine's load:
//
//   valgrind --tool=callgrind --toggle-collect='*UrKinematics::solveAll*'
//            build/kin2-rel/tests/perf/kinematics/ur_ik_calls all
//   (Ir total / 2000 = instructions per solveAll; `nearest` and
//   '*UrKinematics::solveNearest*' for the nearest-to-seed selection)

#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "skillsynth/host/kinematics/kinematics_config.hpp"
#include "skillsynth/host/kinematics/ur_ik.hpp"

namespace kin = skillsynth::host::kinematics;

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "all";
  const kin::RobotKinematics robot = kin::loadRobotKinematics("config/ur5.yaml");
  const kin::UrKinematics ur(robot.chain);
  // Same targets as kinematics_bench: joints uniform in [-3, 3] rad, seed 2.
  std::mt19937 rng(2);
  std::vector<kin::Pose> targets;
  for (int i = 0; i < 2000; ++i) {
    kin::JointVector q(6);
    for (int k = 0; k < 6; ++k) {
      q[k] = std::uniform_real_distribution<double>(-3.0, 3.0)(rng);
    }
    targets.push_back(robot.chain.forward(q));
  }
  kin::UrJoints seed;
  seed << 0.0, -1.5, 1.5, -1.5, -1.5, 0.0;
  double checksum = 0.0;
  int solutions = 0;
  for (const kin::Pose& target : targets) {
    if (mode == "nearest") {
      const auto q = ur.solveNearest(target, seed);
      checksum += q ? (*q)[0] : 0.0;
      solutions += q ? 1 : 0;
    } else {
      const kin::UrSolutions all = ur.solveAll(target);
      checksum += all.count > 0 ? all.q[0][0] : 0.0;
      solutions += all.count;
    }
  }
  std::printf("%s: %zu targets, %d solutions, checksum %.12f\n", mode.c_str(), targets.size(),
              solutions, checksum);
  return 0;
}
