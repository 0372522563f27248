#pragma once
// The `kinematics:` section of a robot description (config/*.yaml). The HAL
// loader skips this key; the host tools read it here. Three models:
//  - `ur`: a six-joint standard-DH chain with the UR structure (closed-form IK);
//  - `chain`: any standard-DH chain (numerical IK), e.g. the KUKA LBR iiwa;
//  - `gifu_hand`: shared finger geometry and table resolution, one base
//    transform per finger, and the thumb as a DH chain.
// Lengths in metres (`_m`), angles in radians (`_rad`). Loading is non-RT.

#include <string>
#include <vector>

#include "skillsynth/host/kinematics/dh_chain.hpp"
#include "skillsynth/host/kinematics/finger_ik_table.hpp"

namespace skillsynth::host::kinematics {

enum class KinematicsModel { kUr, kChain, kGifuHand };

struct FingerPlacement {
  std::string name;  ///< index, middle, ring, little
  Pose T_hand_finger = Pose::Identity();
};

struct GifuHandKinematics {
  FingerGeometry finger;  ///< shared by the four fingers
  FingerTableResolution table;
  std::vector<FingerPlacement> fingers;
  DhChain thumb;  ///< in the hand frame (its base transform included)
};

struct RobotKinematics {
  std::string name;
  std::string source_file;
  std::string source;  ///< citation of the parameters, as written in the YAML
  KinematicsModel model = KinematicsModel::kChain;
  DhChain chain;            ///< kUr and kChain
  GifuHandKinematics hand;  ///< kGifuHand
};

/// Loads and checks `path`. Throws InputError ("file:line: what") on a missing
/// file, a missing or malformed key, or inconsistent limits.
[[nodiscard]] RobotKinematics loadRobotKinematics(const std::string& path);

/// Names of the actuated joints of a finger: `f_abd`, `f_prox`, `f_mid`.
[[nodiscard]] std::vector<std::string> fingerActuatorNames(const std::string& finger);

}  // namespace skillsynth::host::kinematics
