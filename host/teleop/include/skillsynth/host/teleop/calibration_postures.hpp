#pragma once
// The postures of the calibration session (`calibrate --capture`): the robot
// is commanded to each, the operator shapes their hand like it, and each
// fingertip gives one pair (h: the operator's fingertip in their hand frame,
// g: the robot's fingertip by forward kinematics of the commanded posture).
// The study uses four postures of four fingertips: 16 pairs.
//
// A postures file is YAML:
//
//   postures:
//     - name: flat
//       say: the hand flat, fingers straight and together   # what the operator is told
//       joints: {index_prox: 0.0, index_mid: 0.0, ...}      # rad; a joint not listed is 0
//
// Built-in defaults for the Gifu Hand (defaultCalibrationPostures) spread the
// fingertips in all three directions of the hand frame, inside the
// description's limits. Non-RT host code; bad input throws InputError
// naming file:line and the field.

#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "skillsynth/host/kinematics/kinematics_config.hpp"
#include "skillsynth/host/kinematics/robot_ik.hpp"
#include "skillsynth/host/teleop/teleop_mapper.hpp"

namespace skillsynth::host::teleop {

struct CalibrationPosture {
  std::string name;
  std::string say;                           ///< the instruction to the operator
  std::map<std::string, double> joints_rad;  ///< actuator name -> angle; absent: 0
  std::size_t line = 0;                      ///< file line (0: built in)
};

/// Four postures for the Gifu Hand: flat, spread, claw, grasp.
[[nodiscard]] std::vector<CalibrationPosture> defaultCalibrationPostures();

[[nodiscard]] std::vector<CalibrationPosture> readCalibrationPostures(const std::string& path);
/// From YAML text; `name` stands for the file in messages.
[[nodiscard]] std::vector<CalibrationPosture> parseCalibrationPostures(const std::string& text,
                                                                       const std::string& name);

/// The posture as a joint vector in `names` order. Throws InputError naming
/// `source`, the posture and the joint for a joint the robot does not have or
/// an angle outside `limits`.
[[nodiscard]] std::vector<double> postureVector(const CalibrationPosture& posture,
                                                const std::vector<std::string>& names,
                                                const std::vector<JointLimit>& limits,
                                                const std::string& source);

/// Forward kinematics of the calibration's fingers: each finger's fingertip
/// (mm, robot hand frame) for a joint vector in controller order.
class FingertipKinematics {
 public:
  /// Throws InputError for a finger the robot lacks or a joint of it the
  /// controller does not have.
  FingertipKinematics(const kinematics::RobotKinematics& robot,
                      const std::vector<std::string>& fingers,
                      const std::vector<std::string>& joint_names);
  ~FingertipKinematics();
  FingertipKinematics(const FingertipKinematics&) = delete;
  FingertipKinematics& operator=(const FingertipKinematics&) = delete;

  [[nodiscard]] std::vector<Eigen::Vector3d> tipsMm(const std::vector<double>& q_rad) const;

 private:
  std::vector<std::unique_ptr<kinematics::RobotIk>> parts_;
  std::vector<std::vector<std::size_t>> joints_;  ///< controller index of each part's joints
};

}  // namespace skillsynth::host::teleop
