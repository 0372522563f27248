// `skillsynth mocap-synth -o take.tsv`: a synthetic mocap take (Qualisys TSV)
// whose fingertip markers follow the robot's forward kinematics of a smooth
// joint motion, with the identity calibration beside it and the joint motion
// as ground truth, so `mocap-replay` + `teleop` can be run and checked
// without a motion-capture system (teleop/synthetic_take.hpp).

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/host/calib/calibration_file.hpp"
#include "skillsynth/host/kinematics/kinematics_config.hpp"
#include "skillsynth/host/recording.hpp"
#include "skillsynth/host/teleop/synthetic_take.hpp"

namespace skillsynth::cli {
namespace {

struct SynthOptions {
  std::string output;
  std::string calib_out;
  std::string truth_out;
  std::string fingertips_csv;
  std::string robot = "config/gifu_hand.yaml";
  host::teleop::SyntheticTakeOptions take;
  bool json = false;
};

int runSynth(const SynthOptions& o) {
  const auto robot = host::kinematics::loadRobotKinematics(o.robot);
  const host::teleop::SyntheticTake take = host::teleop::makeSyntheticTake(robot, o.take);
  base::writeFileAtomically(o.output, take.tsv);
  if (!o.calib_out.empty()) {
    host::calib::FitResult identity;
    identity.model = host::calib::FitModel::kRigid;
    base::writeFileAtomically(o.calib_out, host::calib::formatCalibrationYaml(
                                               identity, "mocap-synth (identity: synthetic take)"));
  }
  if (!o.fingertips_csv.empty()) {
    base::writeFileAtomically(o.fingertips_csv, take.fingertips_csv);
  }
  if (!o.truth_out.empty()) {
    host::writeRecording(o.truth_out, take.truth);
  }
  if (o.json) {
    std::cout << nlohmann::json{{"output", o.output},
                                {"frames", take.truth.sampleCount()},
                                {"rate_hz", o.take.rate_hz},
                                {"markers", take.markers}}
                     .dump()
              << "\n";
  } else {
    std::cerr << "mocap-synth: " << take.truth.sampleCount() << " frames at " << o.take.rate_hz
              << " Hz, markers";
    for (std::size_t i = 0; i < take.markers.size(); ++i) {
      std::cerr << (i ? ", " : " ") << i + 1 << " " << take.markers[i];
    }
    std::cerr << "; wrote " << o.output << "\n";
  }
  return kExitOk;
}

const CommandRegistration kRegistration{
    "mocap-synth",
    "write a synthetic mocap take (Qualisys TSV) whose fingertips follow the robot's forward "
    "kinematics, for replay and teleop without a mocap system",
    [](CLI::App& sub) {
      auto o = std::make_shared<SynthOptions>();
      sub.add_option("-o,--output", o->output, "the take, Qualisys TSV")->required();
      sub.add_option("--calib-out", o->calib_out, "write the identity calibration YAML here");
      sub.add_option("--truth", o->truth_out, "write the joint motion (recording CSV, rad) here");
      sub.add_option("--fingertips-csv", o->fingertips_csv,
                     "also write the fingertips in the hand frame as a CSV of fingertip positions "
                     "(mm; replay it with teleop --base none)");
      sub.add_option("--robot", o->robot, "robot description with kinematics")
          ->capture_default_str();
      sub.add_option("--duration", o->take.duration_s, "seconds")
          ->capture_default_str()
          ->check(CLI::Range(0.1, 3600.0));
      sub.add_option("--rate", o->take.rate_hz, "frames per second")
          ->capture_default_str()
          ->check(CLI::Range(1.0, 1000.0));
      sub.add_option("--fingers", o->take.fingers, "fingers with a fingertip marker")
          ->delimiter(',')
          ->capture_default_str();
      sub.add_flag("--json", o->json, "print a JSON summary on stdout");
      return [o] { return runSynth(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
