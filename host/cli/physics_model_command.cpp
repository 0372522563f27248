// `skillsynth physics-model [--robot FILE] [-o model.xml] [--balls KIND]`:
// the physics bench's MJCF (host/physics/hand_mjcf.hpp) from one robot
// description, loaded once through MuJoCo to check it. Without -o it is
// printed. config/gifu_hand_mujoco.xml, which `skillsynth-rt --hal mujoco`
// loads, is this command's output for config/gifu_hand.yaml.

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "command_registry.hpp"
#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/hal/config_error.hpp"
#include "skillsynth/hal/mujoco/mujoco_scene.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/kinematics/kinematics_config.hpp"
#include "skillsynth/host/physics/hand_mjcf.hpp"

namespace skillsynth::cli {
namespace {

struct PhysicsModelOptions {
  std::string robot = "config/gifu_hand.yaml";
  std::string output;
  std::string balls;
  bool json = false;
};

int run(const PhysicsModelOptions& o) {
  std::string xml;
  try {
    const hal::RobotConfig robot = hal::loadRobotConfig(o.robot);
    const auto kin = host::kinematics::loadRobotKinematics(o.robot);
    const auto physics = host::physics::loadPhysicsConfig(o.robot);
    xml = host::physics::generateHandMjcf(robot, kin, physics, o.balls);
  } catch (const hal::ConfigError& e) {
    std::cerr << "physics-model: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const host::InputError& e) {
    std::cerr << "physics-model: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "physics-model: " << o.robot << ": " << e.what() << "\n";
    return kExitBadInput;
  }
  try {
    (void)hal::mujoco::MujocoScene::fromXml(xml, o.robot + " (generated MJCF)");
  } catch (const std::exception& e) {
    std::cerr << "physics-model: " << e.what() << "\n";
    return kExitFailed;
  }
  if (o.output.empty()) {
    std::cout << xml;
    return kExitOk;
  }
  base::writeFileAtomically(o.output, xml);
  if (o.json) {
    std::cout
        << nlohmann::json{{"robot", o.robot}, {"output", o.output}, {"bytes", xml.size()}}.dump()
        << "\n";
  } else {
    std::cerr << "physics-model: wrote " << o.output << " (" << xml.size() << " bytes)\n";
  }
  return kExitOk;
}

const CommandRegistration kRegistration{
    "physics-model", "write the physics bench's MuJoCo model (MJCF) of a robot description",
    [](CLI::App& sub) {
      auto o = std::make_shared<PhysicsModelOptions>();
      sub.add_option("--robot", o->robot, "robot description with kinematics: and physics:")
          ->capture_default_str();
      sub.add_option("-o,--output", o->output, "MJCF file to write (default: standard output)");
      sub.add_option("--balls", o->balls,
                     "ball kind of physics.balls (default: physics.ball_pair)");
      sub.add_flag("--json", o->json, "print a summary as one JSON object");
      return [o]() { return run(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
